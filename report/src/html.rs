//! `index.html`: the run's outcome, metrics, figures and tables, in one file that works
//! offline. The figures are inlined and zoomable: a small hand-written script (no library, no
//! network) changes each SVG's `viewBox` — wheel zooms about the pointer, drag pans,
//! double-click resets. Each figure's SVG file is linked beside it.

use crate::format;
use std::path::PathBuf;

/// Zoom and pan by the `viewBox`, for every inlined figure.
pub const ZOOM_JS: &str = r#"document.querySelectorAll('figure.fig svg').forEach(function (s) {
  var v0 = s.getAttribute('viewBox').split(' ').map(Number), v = v0.slice(), drag = null;
  function set() { s.setAttribute('viewBox', v.join(' ')); }
  function at(e) {
    var r = s.getBoundingClientRect();
    return [v[0] + (e.clientX - r.left) / r.width * v[2], v[1] + (e.clientY - r.top) / r.height * v[3]];
  }
  s.addEventListener('wheel', function (e) {
    e.preventDefault();
    var p = at(e), k = Math.min(e.deltaY < 0 ? 0.8 : 1.25, v0[2] / v[2]);
    v = [p[0] - (p[0] - v[0]) * k, p[1] - (p[1] - v[1]) * k, v[2] * k, v[3] * k];
    set();
  }, { passive: false });
  s.addEventListener('mousedown', function (e) { e.preventDefault(); drag = [e.clientX, e.clientY, v[0], v[1]]; });
  window.addEventListener('mousemove', function (e) {
    if (!drag) return;
    var r = s.getBoundingClientRect();
    v[0] = drag[2] - (e.clientX - drag[0]) / r.width * v[2];
    v[1] = drag[3] - (e.clientY - drag[1]) / r.height * v[3];
    set();
  });
  window.addEventListener('mouseup', function () { drag = null; });
  s.addEventListener('dblclick', function () { v = v0.slice(); set(); });
});
"#;

pub use seahelm_common::markup::escape;

/// A time in s as `h:mm:ss (N s)`; `0:04:03` rather than `4:03` when the run lasts an hour or
/// more, so a column reads alike.
fn when(v: &serde_json::Value, long: bool) -> String {
    match v.as_f64() {
        Some(t) => format!(
            "{} <small>({} s)</small>",
            clock(t, long),
            format::sig(t, 6)
        ),
        None => "—".into(),
    }
}

fn clock(t: f64, long: bool) -> String {
    let s = format::hms(t);
    if long && t.abs() < 3599.5 {
        format!("0:{s:0>5}")
    } else {
        s
    }
}

/// The page; the error names a figure that could not be read back.
pub fn index(
    summary: &serde_json::Value,
    figures: &[PathBuf],
) -> Result<String, (PathBuf, std::io::Error)> {
    let title = summary["mission"].as_str().unwrap_or("Seahelm run");
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">");
    h.push_str(&format!("<title>{}</title>", escape(title)));
    h.push_str(
        "<style>body{font-family:sans-serif;font-size:16px;margin:2em;max-width:1250px}\
         table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}\
         td.n{text-align:right;font-variant-numeric:tabular-nums}\
         figure.fig{margin:1.5em 0}figure.fig svg{width:100%;height:auto;border:1px solid #eee;cursor:grab}\
         figcaption{color:#555}</style></head><body>\n",
    );
    h.push_str(&format!("<h1>{}</h1>\n", escape(title)));
    let sim = summary["sim_time_s"].as_f64().unwrap_or(0.0);
    let long = sim >= 3600.0;
    h.push_str(&format!(
        "<p>Vehicle: <b>{}</b>. Outcome: <b>{}</b>. Simulated {} ({} s) in {} s of wall time.</p>\n",
        escape(summary["vehicle"].as_str().unwrap_or("?")),
        escape(summary["outcome"].as_str().unwrap_or("?")),
        format::hms(sim),
        format::sig(sim, 6),
        format::sig(summary["wall_time_s"].as_f64().unwrap_or(0.0), 3),
    ));
    if let Some(start) = summary["started_utc"].as_str() {
        let when = start.replacen('T', " ", 1).replace('Z', " UTC");
        let clock = match format::Clock::of(summary) {
            Some(c) if c.rate == 1.0 => {
                "in real time: the hour axes also read UTC time of day".to_string()
            }
            Some(c) => format!(
                "paced at {}× real time: the hour axes also read UTC time of day",
                format::sig(c.rate, 4)
            ),
            None => {
                "as fast as the simulation goes, so its mission time is no clock time".to_string()
            }
        };
        h.push_str(&format!(
            "<p>Started {}, flown {}.</p>\n",
            escape(&when),
            escape(&clock)
        ));
    }
    if let Some(m) = summary["metrics"].as_object() {
        h.push_str("<h2>Metrics</h2><table>");
        for (k, v) in m {
            let shown = match v.as_f64() {
                Some(x) => format::quantity(k, x),
                None if v.is_null() => "—".into(),
                None => v.to_string(),
            };
            h.push_str(&format!(
                "<tr><th>{}</th><td class=\"n\">{}</td></tr>",
                escape(k),
                escape(&shown)
            ));
        }
        h.push_str("</table>\n");
    }
    h.push_str(
        "<h2>Figures</h2>\n<p>Wheel over a figure to zoom about the pointer, drag to pan, \
         double-click to reset.</p>\n",
    );
    for f in figures {
        let name = f.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let svg = std::fs::read_to_string(f).map_err(|e| (f.clone(), e))?;
        h.push_str(&format!(
            "<figure class=\"fig\" id=\"{0}\">{1}<figcaption><a href=\"{0}\">{0}</a></figcaption></figure>\n",
            escape(name),
            strip_prolog(&svg)
        ));
    }
    if let Some(b) = summary["behaviours"].as_array() {
        h.push_str("<h2>Behaviours</h2><table><tr><th>name</th><th>status</th><th>start</th><th>end</th><th>duration</th></tr>");
        for x in b {
            let dur = match (x["start_s"].as_f64(), x["end_s"].as_f64()) {
                (Some(a), Some(b)) => clock(b - a, long),
                _ => "—".into(),
            };
            h.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                escape(x["name"].as_str().unwrap_or("")),
                escape(x["status"].as_str().unwrap_or("")),
                when(&x["start_s"], long),
                when(&x["end_s"], long),
                dur
            ));
        }
        h.push_str("</table>\n");
    }
    if let Some(e) = summary["events"].as_array() {
        h.push_str("<h2>Events</h2><table><tr><th>time</th><th>kind</th><th>detail</th></tr>");
        for x in e {
            h.push_str(&format!(
                "<tr><td class=\"n\">{}</td><td>{}</td><td>{}</td></tr>",
                when(&x["t"], long),
                escape(x["kind"].as_str().unwrap_or("")),
                escape(x["detail"].as_str().unwrap_or(""))
            ));
        }
        h.push_str("</table>\n");
    }
    h.push_str("<script>\n");
    h.push_str(ZOOM_JS);
    h.push_str("</script>\n</body></html>\n");
    Ok(h)
}

/// The `<svg …>` element of a file, without an XML declaration before it.
fn strip_prolog(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |i| &svg[i..])
}
