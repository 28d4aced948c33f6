//! Figures and the HTML report: every SVG is complete and non-empty, the
//! page embeds them all and needs no network.

use std::path::Path;

#[test]
fn report_embeds_every_figure_as_complete_svg() {
    let mut entries = Vec::new();
    for name in [
        "thesis-pi-code",
        "dual-arm",
        "thesis-track-sliding-60",
        "panda-sphere-sd",
    ] {
        let scenario =
            manip_sim::Scenario::from_toml(manip_sim::bundled(name).unwrap().text, Path::new("."))
                .unwrap();
        let run = manip_sim::run(&scenario).unwrap();
        let figures = manip_sim::figures(&scenario, &run);
        assert!(!figures.is_empty(), "{name}");
        for f in &figures {
            assert!(
                f.svg
                    .starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""),
                "{name} {}",
                f.file
            );
            assert!(f.svg.trim_end().ends_with("</svg>"), "{name} {}", f.file);
            assert_eq!(f.svg.matches("<svg").count(), 1);
            // Every polyline has points, and every element opened is closed.
            for line in f.svg.lines().filter(|l| l.contains("<polyline")) {
                assert!(
                    !line.contains("points=\"\""),
                    "{name} {}: empty polyline",
                    f.file
                );
            }
            assert_eq!(
                f.svg.matches('<').count(),
                f.svg.matches('>').count(),
                "{name} {}",
                f.file
            );
        }
        entries.push(manip_sim::ReportEntry {
            name: name.to_owned(),
            description: scenario.description.clone(),
            summary: manip_sim::summary_json(&run),
            figures,
        });
    }
    let html = manip_sim::html_report(&entries);
    let figure_count: usize = entries.iter().map(|e| e.figures.len()).sum();
    assert_eq!(html.matches("<svg").count(), figure_count);
    assert_eq!(html.matches("</svg>").count(), figure_count);
    assert!(
        !html.contains("http://")
            || html.matches("http://").count()
                == html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count(),
        "no external resources"
    );
    assert!(html.contains("thesis-track-sliding-60") && html.contains("max tracking error (rad)"));
}
