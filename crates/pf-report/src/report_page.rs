//! `pfbench report`: the `index.html` of a result directory, rebuilt from its JSON (any
//! schema version) with its plots redrawn, and of a tree of them with a page linking each
//! (docs/design.md §7.3). Nothing is rerun.

use std::path::{Path, PathBuf};

use super::chart::{Chart, write_chart};
use super::error::{ReportError, Result};
use super::html::{InlinePlot, Page, page_html};
use pf_schema::{FileError, Metadata};
use pf_schema::{read_text, write_atomic};

/// The page's name in every result directory.
pub(crate) const INDEX_HTML: &str = "index.html";

/// The notes of a directory written before reports were JSON (and of `results/` itself).
const README: &str = "README.md";

/// A report as its page shows it, read from its JSON by its experiment.
pub struct ReportContent {
    /// The experiment that wrote it (`compare`).
    pub experiment: String,
    /// How it was made.
    pub metadata: Metadata,
    /// Its Markdown (the body of the page, and its `.md` file).
    pub markdown: String,
    /// The Markdown file written beside the JSON, if any.
    pub markdown_file: Option<&'static str>,
    /// Its charts.
    pub charts: Vec<Chart>,
}

/// How the pages find the report of a directory (the experiments' list answers).
pub trait ReportReader {
    /// The report in `dir`, if it holds one.
    fn report_in(&self, dir: &Path) -> Option<Result<ReportContent, ReportError>>;
    /// The report files looked for, for an error message.
    fn report_files(&self) -> String;
}

/// The charts `charts`, redrawn into `dir`, with their SVG text.
fn plots(dir: &Path, charts: &[Chart]) -> Result<Vec<InlinePlot>> {
    charts
        .iter()
        .map(|chart| {
            let [_, svg] = write_chart(dir, chart)?;
            Ok(InlinePlot {
                stem: chart.stem.clone(),
                svg: read_text(&svg)?,
            })
        })
        .collect()
}

/// The entries of `dir` (an error names it).
fn entries(dir: &Path) -> Result<Vec<PathBuf>> {
    Ok(std::fs::read_dir(dir)
        .map_err(|source| FileError::Io {
            path: dir.to_path_buf(),
            action: "cannot read",
            source,
        })?
        .flatten()
        .map(|e| e.path())
        .collect())
}

/// The files of `dir` the page links, sorted: its CSV, JSON and Markdown files and its
/// folders (`cases/` and the like).
fn data_files(dir: &Path) -> Result<Vec<String>> {
    let mut files = Vec::new();
    for path in entries(dir)? {
        let name = path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let data = path
            .extension()
            .is_some_and(|e| e == "csv" || e == "json" || e == "md");
        if path.is_file() && data {
            files.push(name);
        } else if path.is_dir() {
            files.push(format!("{name}/"));
        }
    }
    files.sort();
    Ok(files)
}

/// The PNG pictures of `dir`, sorted.
fn pictures(dir: &Path) -> Result<Vec<String>> {
    let mut found: Vec<String> = entries(dir)?
        .into_iter()
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "png"))
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    found.sort();
    Ok(found)
}

/// The page of a directory whose only report is its README.md (results written before
/// reports were JSON): the README, its pictures and its files.
fn notes_page(dir: &Path) -> Result<Page<'static>> {
    let markdown = read_text(&dir.join(README))?;
    Ok(Page {
        title: format!("notes: {}", dir.display()),
        metadata: None,
        markdown,
        plots: Vec::new(),
        pictures: pictures(dir)?,
        files: data_files(dir)?,
    })
}

/// The page's Markdown: the directory's findings page (its README.md), if it has one, then
/// the report's own Markdown.
fn with_findings(dir: &Path, report: String) -> Result<String> {
    let findings = dir.join(README);
    if !findings.is_file() {
        return Ok(report);
    }
    Ok(format!(
        "{}\n\n---\n\n{report}",
        read_text(&findings)?.trim_end()
    ))
}

/// What [`write_report_page`] wrote.
pub struct PageWritten {
    /// The page.
    pub path: PathBuf,
    /// Its title.
    pub title: String,
    /// Files written: the page, the Markdown file and the charts (PNG and SVG each).
    pub files: usize,
}

/// Writes `dir/index.html` from `content`, the report in `dir` (none: from its README.md),
/// with the report's Markdown file and charts redrawn; a report's page opens with the
/// directory's findings page (README.md) where there is one.
pub fn write_report_page(dir: &Path, content: Option<ReportContent>) -> Result<PageWritten> {
    let path = dir.join(INDEX_HTML);
    let Some(content) = content else {
        if !dir.join(README).is_file() {
            return Err(ReportError::NotAResultDir {
                path: dir.to_path_buf(),
                looked_for: "report".to_string(),
            });
        }
        let page = notes_page(dir)?;
        write_atomic(&path, page_html(&page).as_bytes())?;
        return Ok(PageWritten {
            path,
            title: page.title,
            files: 1,
        });
    };
    let md_file = content.markdown_file;
    if let Some(name) = md_file {
        write_atomic(&dir.join(name), content.markdown.as_bytes())?;
    }
    let page = Page {
        title: format!("{}: {}", content.experiment, dir.display()),
        metadata: Some(&content.metadata),
        markdown: with_findings(dir, content.markdown)?,
        plots: plots(dir, &content.charts)?,
        pictures: Vec::new(),
        files: data_files(dir)?,
    };
    write_atomic(&path, page_html(&page).as_bytes())?;
    Ok(PageWritten {
        path,
        files: 1 + usize::from(md_file.is_some()) + 2 * page.plots.len(),
        title: page.title,
    })
}

/// The page of `dir` from the report `reports` find there, else from its README.md.
fn page_of(dir: &Path, reports: &dyn ReportReader) -> Result<PageWritten> {
    let content = reports.report_in(dir).transpose()?;
    if content.is_none() && !dir.join(README).is_file() {
        return Err(ReportError::NotAResultDir {
            path: dir.to_path_buf(),
            looked_for: reports.report_files(),
        });
    }
    write_report_page(dir, content)
}

/// Whether `dir` gets a page: it holds a report or a README.md.
fn is_result_dir(dir: &Path, reports: &dyn ReportReader) -> bool {
    reports.report_in(dir).is_some() || dir.join(README).is_file()
}

/// Every result directory under `root` (itself included), depth first in name order; the
/// per-case folders (`cases/`, `runs/`, `frames/`, `pictures/`) are not searched.
pub(crate) fn result_dirs(root: &Path, reports: &dyn ReportReader) -> Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    if is_result_dir(root, reports) {
        found.push(root.to_path_buf());
    }
    let mut children: Vec<PathBuf> = entries(root)?
        .into_iter()
        .filter(|p| p.is_dir())
        .filter(|p| {
            let name = p.file_name().unwrap_or_default().to_string_lossy();
            !matches!(name.as_ref(), "cases" | "runs" | "frames" | "pictures")
        })
        .collect();
    children.sort();
    for child in children {
        found.extend(result_dirs(&child, reports)?);
    }
    Ok(found)
}

/// Writes the page of every result directory below `root` and `root/index.html`: the
/// README.md of `root`, if any, then a link to each page; returns the pages written.
pub(crate) fn write_report_tree(root: &Path, reports: &dyn ReportReader) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let mut links = String::from("\n## Pages\n\n");
    for dir in result_dirs(root, reports)? {
        if dir == root {
            continue;
        }
        let page = page_of(&dir, reports)?;
        let link = page.path.strip_prefix(root).unwrap_or(&page.path);
        links.push_str(&format!("- [{}]({})\n", page.title, link.display()));
        written.push(page.path);
    }
    if written.is_empty() {
        return Err(ReportError::NoResultDirs {
            path: root.to_path_buf(),
        });
    }
    let readme = match root.join(README) {
        path if path.is_file() => read_text(&path)?,
        _ => String::new(),
    };
    let page = Page {
        title: format!("pfbench results: {}", root.display()),
        metadata: None,
        markdown: readme + &links,
        plots: Vec::new(),
        pictures: Vec::new(),
        files: Vec::new(),
    };
    let path = root.join(INDEX_HTML);
    write_atomic(&path, page_html(&page).as_bytes())?;
    written.push(path);
    Ok(written)
}

/// `pfbench report DIR`: the page of the report in DIR; else, when result directories lie
/// below DIR, theirs and DIR's index; else the page of DIR's README.md.
pub fn write_reports(dir: &Path, reports: &dyn ReportReader) -> Result<Vec<PathBuf>> {
    let below = result_dirs(dir, reports)?.iter().any(|d| d != dir);
    match reports.report_in(dir).is_none() && below {
        true => write_report_tree(dir, reports),
        false => Ok(vec![page_of(dir, reports)?.path]),
    }
}
