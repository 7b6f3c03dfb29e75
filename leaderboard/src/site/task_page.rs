//! Task pages: `tasks.html` lists the tasks; `tasks/<name>.html` says what a task is, its
//! exact protocol, and for every split the agent's camera view and the scripted oracle solving
//! one evaluation task.

use super::html::{self, esc, facts, slug, table, Cell};
use super::{Page, SiteInput, TaskInfo};

/// The page of the task `task_id` (`spp-v2`) relative to the site root, if the site has one:
/// the same task name at any version (the page says which version it describes).
pub(crate) fn page_of_task(task_id: &str, input: &SiteInput) -> Option<String> {
    let name = task_id.rsplit_once("-v").map_or(task_id, |(n, _)| n);
    input.tasks.iter().find(|t| t.id == task_id || t.name == name).map(file_of)
}

fn file_of(t: &TaskInfo) -> String {
    format!("tasks/{}.html", slug(&t.name))
}

fn index(input: &SiteInput) -> Page {
    let rows: Vec<(String, Vec<Cell>)> = input
        .tasks
        .iter()
        .map(|t| {
            let link = format!("<a href=\"{}\">{}</a>", file_of(t), esc(&t.id));
            let splits: Vec<&str> = t.splits.iter().map(|s| s.name.as_str()).collect();
            let cells = vec![
                Cell::Html(link, t.id.clone()),
                Cell::Text(t.description.clone()),
                Cell::Text(splits.join(", ")),
            ];
            (String::new(), cells)
        })
        .collect();
    let body = if rows.is_empty() {
        "<p>The site was built without task pages.</p>\n".to_string()
    } else {
        table(&["task", "description", "splits"], &rows)
    };
    Page { path: "tasks.html".into(), html: html::page("Tasks", 0, &body) }
}

fn task(t: &TaskInfo) -> Page {
    let mut body = format!("<p class=\"lead\">{}</p>\n<h2>Protocol</h2>\n", esc(&t.description));
    let protocol: Vec<(&str, String)> =
        t.protocol.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
    body.push_str(&facts(&protocol));
    body.push_str("<h2>Splits</h2>\n");
    for s in &t.splits {
        body.push_str(&format!(
            "<section class=\"split\" id=\"{}\">\n<h3>{} <small>({}, {} evaluation episodes)</small>\
             </h3>\n<p>{}</p>\n",
            slug(&s.name),
            esc(&s.name),
            esc(&s.role),
            s.episodes,
            esc(&s.description)
        ));
        if let Some(p) = &s.prompt {
            body.push_str(&format!("<p>Prompt of evaluation task 0: <q>{}</q></p>\n", esc(p)));
        }
        body.push_str("<div class=\"views\">\n");
        for m in s.views.iter().chain(&s.strip) {
            let caption = if s.strip.as_ref() == Some(m) { &s.strip_caption } else { &m.alt };
            body.push_str(&format!(
                "<figure><img src=\"../media/{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
                esc(&m.file),
                esc(&m.alt),
                esc(caption)
            ));
        }
        body.push_str("</div>\n</section>\n");
    }
    Page { path: file_of(t), html: html::page(&format!("Task {}", t.id), 1, &body) }
}

/// `tasks.html` and one page per task.
pub(crate) fn pages(input: &SiteInput) -> Vec<Page> {
    let mut out = vec![index(input)];
    out.extend(input.tasks.iter().map(task));
    out
}
