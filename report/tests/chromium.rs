//! Every figure and the page, rendered by headless Chromium, shows something: a screenshot
//! with many colours, a fair share of non-white pixels, and the series colours of the data.
//! Without Chromium this test fails and says what to install; it never passes silently.

use seahelm_report::{generate, html::ZOOM_JS, png, screenshot};

#[test]
fn every_figure_renders_in_headless_chromium_and_is_not_blank() {
    if let Err(hint) = screenshot::chromium() {
        panic!("{hint}");
    }
    let dir = std::env::temp_dir().join(format!("seahelm-chromium-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Every column a slow sinusoid of its own phase, so every figure has data to draw.
    let names = [
        "navigation.north_m",
        "navigation.east_m",
        "navigation.depth_m",
        "navigation.altitude_m",
        "navigation.heading_deg",
        "navigation.pitch_deg",
        "navigation.u_mps",
        "navigation.v_mps",
        "truth.north_m",
        "truth.east_m",
        "truth.depth_m",
        "truth.altitude_m",
        "goal.target_depth_m",
        "goal.safe_depth_m",
        "goal.min_altitude_m",
        "goal.pitch_min_deg",
        "goal.pitch_max_deg",
        "goal.acceptance_radius_m",
        "goal.start_north_m",
        "goal.start_east_m",
        "goal.dest_north_m",
        "goal.dest_east_m",
        "guidance.heading_deg",
        "guidance.pitch_deg",
        "guidance.surge_mps",
        "guidance.sway_mps",
        "guidance.range_to_go_m",
        "guidance.cross_track_m",
        "wrench.demand_x_n",
        "wrench.allocated_x_n",
        "wrench.demand_y_n",
        "wrench.allocated_y_n",
        "wrench.demand_z_n",
        "wrench.allocated_z_n",
        "wrench.demand_k_nm",
        "wrench.allocated_k_nm",
        "wrench.demand_m_nm",
        "wrench.allocated_m_nm",
        "wrench.demand_n_nm",
        "wrench.allocated_n_nm",
        "actuators.propeller_command",
        "actuators.propeller_measured",
        "actuators.rudder_command",
        "actuators.rudder_measured",
    ];
    let mut csv = format!("t,{},helm.behaviour\n", names.join(","));
    for i in 0..600 {
        let t = i as f64;
        let row: Vec<String> = (0..names.len())
            .map(|k| format!("{}", 20.0 + 10.0 * (t / 60.0 + k as f64).sin()))
            .collect();
        let leg = if i < 300 {
            "tree/render/leg 1"
        } else {
            "tree/render/leg 2"
        };
        csv.push_str(&format!("{t},{},{leg}\n", row.join(",")));
    }
    std::fs::write(dir.join("telemetry.csv"), csv).unwrap();
    let summary = serde_json::json!({
        "mission": "render", "vehicle": "alr", "outcome": "completed",
        "behaviours": [
            {"name": "tree/render/leg 1", "status": "success", "start_s": 0.0, "end_s": 300.0},
            {"name": "tree/render/leg 2", "status": "success", "start_s": 300.0, "end_s": 599.0}
        ],
        "events": [{"t": 300.0, "kind": "health_tripped", "detail": "depth"}],
        "plugins": [
            {"role": "effector.propeller", "id": "seahelm.effector.thruster"},
            {"role": "effector.rudder", "id": "seahelm.effector.control_surface"}
        ]
    });
    std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
    let svgs = generate(&dir).unwrap();
    // One Chromium for all figures (each takes seconds to start): a gallery page stacks them
    // as images, at their own size, and each figure's band of the screenshot is checked.
    let mut gallery = String::from("<!DOCTYPE html><html><body style=\"margin:0\">");
    let mut bands = Vec::new();
    let (mut width, mut top) = (0, 0);
    for p in &svgs {
        let (w, h) = screenshot::svg_size(&std::fs::read_to_string(p).unwrap()).unwrap();
        let name = p.file_name().unwrap().to_str().unwrap();
        gallery.push_str(&format!(
            "<img src=\"{name}\" width=\"{w}\" height=\"{h}\" style=\"display:block\">"
        ));
        bands.push((name.to_string(), top, h as usize));
        width = width.max(w);
        top += h as usize;
    }
    gallery.push_str("</body></html>");
    std::fs::write(dir.join("gallery.html"), gallery).unwrap();
    let shot = dir.join("gallery.png");
    screenshot::capture(&dir.join("gallery.html"), &shot, width, top as u32)
        .unwrap_or_else(|e| panic!("{e}"));
    let img = png::decode(&std::fs::read(&shot).unwrap()).unwrap();
    assert_eq!((img.width, img.height), (width as usize, top));
    let mut failures: Vec<String> = bands
        .iter()
        .filter_map(|(name, top, h)| {
            let band = png::Image {
                width: img.width,
                height: *h,
                rgb: img.rgb[top * img.width..(top + h) * img.width].to_vec(),
            };
            not_drawn(name, &band)
        })
        .collect();
    // The page itself, with the figures inlined.
    let shot = dir.join("index.png");
    screenshot::capture(&dir.join("index.html"), &shot, 1280, 2000)
        .unwrap_or_else(|e| panic!("{e}"));
    let img = png::decode(&std::fs::read(&shot).unwrap()).unwrap();
    failures.extend(not_drawn("index.html", &img));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}

/// What says a rendered figure is blank or without data, if anything.
fn not_drawn(name: &str, img: &png::Image) -> Option<String> {
    let non_white = img.non_white() as f64 / (img.width * img.height) as f64;
    // Axes and text alone are about 1 %; a drawn figure is more.
    if non_white <= 0.015 {
        return Some(format!("{name}: only {:.2} % non-white", 100.0 * non_white));
    }
    if img.colours() <= 30 {
        return Some(format!("{name}: {} colours", img.colours()));
    }
    // The data is there: pixels of the first two series colours (Okabe–Ito's blue 0072B2
    // and bluish green 009E73).
    let data = img.count_near([0, 114, 178], 12) + img.count_near([0, 158, 115], 12);
    if data <= 100 {
        return Some(format!("{name}: {data} pixels of the series' colours"));
    }
    None
}

/// The page's zoom script, run by Chromium on a 400 × 200 px figure: a wheel notch up at the
/// centre zooms to 0.8 about it (viewBox 0 0 400 200 → 40 20 320 160), dragging 40 px right
/// pans by 40 × 320/400 = 32 units (→ 8 20 320 160), a double-click resets.
#[test]
fn the_page_script_zooms_pans_and_resets_a_figure() {
    if let Err(hint) = screenshot::chromium() {
        panic!("{hint}");
    }
    let page = std::env::temp_dir().join(format!("seahelm-zoom-{}.html", std::process::id()));
    let html = format!(
        r##"<!DOCTYPE html><html><head><title>none</title></head><body><figure class="fig">
<svg width="400" height="200" viewBox="0 0 400 200" xmlns="http://www.w3.org/2000/svg"><rect width="400" height="200" fill="#0072B2"/></svg>
</figure><script>{ZOOM_JS}</script><script>
var s = document.querySelector('svg'), r = s.getBoundingClientRect();
var at = {{ clientX: r.left + r.width / 2, clientY: r.top + r.height / 2, bubbles: true, cancelable: true }};
s.dispatchEvent(new WheelEvent('wheel', Object.assign({{ deltaY: -100 }}, at)));
var zoomed = s.getAttribute('viewBox');
s.dispatchEvent(new MouseEvent('mousedown', {{ clientX: 100, clientY: 100, bubbles: true, cancelable: true }}));
window.dispatchEvent(new MouseEvent('mousemove', {{ clientX: 140, clientY: 100 }}));
window.dispatchEvent(new MouseEvent('mouseup', {{}}));
var panned = s.getAttribute('viewBox');
s.dispatchEvent(new MouseEvent('dblclick', {{ bubbles: true }}));
document.title = [zoomed, panned, s.getAttribute('viewBox')].join('|');
</script></body></html>"##
    );
    std::fs::write(&page, html).unwrap();
    let dom = screenshot::dump_dom(&page).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_file(&page).ok();
    let title = dom
        .split("<title>")
        .nth(1)
        .and_then(|t| t.split("</title>").next())
        .unwrap_or_else(|| panic!("no title in {dom}"));
    let boxes: Vec<Vec<f64>> = title
        .split('|')
        .map(|b| b.split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    let want = [
        [40.0, 20.0, 320.0, 160.0],
        [8.0, 20.0, 320.0, 160.0],
        [0.0, 0.0, 400.0, 200.0],
    ];
    assert_eq!(boxes.len(), 3, "{title}");
    for (got, want) in boxes.iter().zip(want) {
        assert!(
            got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-6),
            "{title}"
        );
    }
}
