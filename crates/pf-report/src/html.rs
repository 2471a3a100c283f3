//! A self-contained HTML page of one report (docs/design.md §7.3): its metadata, its tables
//! (the report's Markdown, converted), its plots as inline SVG and links to its files. No
//! script, no stylesheet or font from the network: the page reads the same offline.

use pulldown_cmark::{Options, Parser, html};

use pf_schema::Metadata;

/// A plot on the page: its file stem and its SVG text.
pub(crate) struct InlinePlot {
    /// File stem (`<stem>.svg` and `<stem>.png` sit beside the page).
    pub stem: String,
    /// The SVG document.
    pub svg: String,
}

/// Everything one page shows.
pub(crate) struct Page<'a> {
    /// The page's heading (the experiment and its directory).
    pub title: String,
    /// How the report was made; none for reports that carry none.
    pub metadata: Option<&'a Metadata>,
    /// The report's tables and text, as Markdown.
    pub markdown: String,
    /// The plots, in the report's order.
    pub plots: Vec<InlinePlot>,
    /// Pictures beside the page (PNG files, relative links), shown after the plots.
    pub pictures: Vec<String>,
    /// The data files beside the page (relative links).
    pub files: Vec<String>,
}

/// `text` with `& < > " '` escaped for HTML text and attribute values.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Markdown (with GitHub tables) as HTML.
pub(crate) fn markdown_html(markdown: &str) -> String {
    let mut out = String::new();
    html::push_html(&mut out, Parser::new_ext(markdown, Options::ENABLE_TABLES));
    out
}

/// The page's style: readable tables (numbers, right-aligned by their Markdown column, do
/// not wrap), wide ones scroll inside their box.
const STYLE: &str = "body{font-family:sans-serif;margin:1.5em auto;max-width:80em;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:0.8em 0;font-size:0.85em;display:block;overflow-x:auto}\
th,td{border:1px solid #bbb;padding:0.2em 0.5em;text-align:left;vertical-align:top}\
th{background:#eee}td[style*=right],th[style*=right]{white-space:nowrap}\
figure{margin:1em 0}figure svg,figure img{max-width:100%;height:auto}code{font-size:0.95em}";

/// The metadata section: a two-column table.
fn metadata_html(m: &Metadata) -> String {
    let rows = [
        ("commit", m.commit.clone()),
        ("pfbench", m.version.clone()),
        ("compiler", m.rustc.clone()),
        ("build", format!("{} {}", m.profile, m.rustflags)),
        ("CPU", format!("{} ({} logical CPUs)", m.cpu, m.cpus)),
        ("threads", m.threads.to_string()),
        ("started", m.date.clone()),
    ];
    let body: String = rows
        .iter()
        .map(|(k, v)| format!("<tr><th>{k}</th><td>{}</td></tr>\n", escape(v)))
        .collect();
    format!(
        "<section id=\"metadata\"><h2>Run</h2>\n<table class=\"metadata\">\n{body}</table></section>\n"
    )
}

/// The plots section: each SVG inline with links to its files.
fn plots_html(plots: &[InlinePlot]) -> String {
    if plots.is_empty() {
        return String::new();
    }
    let figures: String = plots
        .iter()
        .map(|p| {
            let stem = escape(&p.stem);
            format!(
                "<figure id=\"plot-{stem}\">\n{}\n<figcaption>{stem} (<a href=\"{stem}.svg\">SVG</a>, <a href=\"{stem}.png\">PNG</a>)</figcaption></figure>\n",
                p.svg.trim()
            )
        })
        .collect();
    format!("<section id=\"plots\"><h2>Plots</h2>\n{figures}</section>\n")
}

/// The pictures section: each PNG beside the page as an image.
fn pictures_html(pictures: &[String]) -> String {
    if pictures.is_empty() {
        return String::new();
    }
    let figures: String = pictures
        .iter()
        .map(|p| {
            let p = escape(p);
            format!("<figure><img src=\"{p}\" alt=\"{p}\"><figcaption>{p}</figcaption></figure>\n")
        })
        .collect();
    format!("<section id=\"pictures\"><h2>Pictures</h2>\n{figures}</section>\n")
}

/// The files section: a list of links.
fn files_html(files: &[String]) -> String {
    if files.is_empty() {
        return String::new();
    }
    let items: String = files
        .iter()
        .map(|f| format!("<li><a href=\"{0}\">{0}</a></li>\n", escape(f)))
        .collect();
    format!("<section id=\"files\"><h2>Files</h2>\n<ul>\n{items}</ul></section>\n")
}

/// The whole page: the report (its findings first), its plots, how it was made, its
/// pictures and files.
pub(crate) fn page_html(page: &Page) -> String {
    let title = escape(&page.title);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>pfbench: {title}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{title}</h1>\n<section id=\"report\">\n{}</section>\n{}{}{}{}</body>\n</html>\n",
        markdown_html(&page.markdown),
        plots_html(&page.plots),
        page.metadata.map(metadata_html).unwrap_or_default(),
        pictures_html(&page.pictures),
        files_html(&page.files),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped() {
        assert_eq!(
            escape("a<b & \"c\">'"),
            "a&lt;b &amp; &quot;c&quot;&gt;&#39;"
        );
    }

    #[test]
    fn markdown_tables_become_html_tables() {
        let html = markdown_html("| a | b |\n|---|---:|\n| **1** | 2 |\n");
        assert!(html.contains("<table>"), "{html}");
        assert!(html.contains("<strong>1</strong>"), "{html}");
        assert_eq!(html.matches("<tr>").count(), 2, "{html}");
    }

    #[test]
    fn a_page_holds_its_plots_and_links() {
        let page = Page {
            title: "compare <x>".into(),
            metadata: None,
            markdown: "# T\n".into(),
            plots: vec![InlinePlot {
                stem: "ms".into(),
                svg: "<svg></svg>".into(),
            }],
            pictures: vec!["start.png".into()],
            files: vec!["table.csv".into()],
        };
        let html = page_html(&page);
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains("<title>pfbench: compare &lt;x&gt;</title>"));
        assert!(html.contains("<figure id=\"plot-ms\">\n<svg></svg>"));
        assert!(html.contains("<a href=\"table.csv\">table.csv</a>"));
        assert!(html.contains("<img src=\"start.png\""));
        assert!(!html.contains("<script"));
        assert!(!html.contains("http"), "no network reference: {html}");
    }
}
