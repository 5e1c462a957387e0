//! The batch report: JSON for programs, JUnit XML for CI systems to render.

use crate::run::{RobotResult, Status};
use serde::{Deserialize, Serialize};

/// Counts of a batch.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Summary {
    /// Robots run.
    pub total: usize,
    /// Passed.
    pub pass: usize,
    /// Kinematics differ.
    pub differs: usize,
    /// Representation differs.
    pub representation: usize,
    /// Expected file missing.
    pub missing: usize,
    /// Expected file written.
    pub updated: usize,
    /// Bad input.
    pub error: usize,
    /// Failed verification.
    pub unverified: usize,
}

/// The whole report (`--report FILE.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BatchReport {
    /// Format version, `"1"`.
    pub dhx: String,
    /// Counts.
    pub summary: Summary,
    /// Wall time of the batch (s).
    pub seconds: f64,
    /// One entry per robot, by id.
    pub robots: Vec<RobotResult>,
}

impl BatchReport {
    /// The report of `robots`, which took `seconds`.
    pub fn new(robots: Vec<RobotResult>, seconds: f64) -> Self {
        let mut s = Summary {
            total: robots.len(),
            ..Summary::default()
        };
        for r in &robots {
            match r.status {
                Status::Pass => s.pass += 1,
                Status::Differs => s.differs += 1,
                Status::Representation => s.representation += 1,
                Status::Missing => s.missing += 1,
                Status::Updated => s.updated += 1,
                Status::Error => s.error += 1,
                Status::Unverified => s.unverified += 1,
            }
        }
        Self {
            dhx: "1".into(),
            summary: s,
            seconds,
            robots,
        }
    }

    /// Whether any robot fails the job.
    pub fn failed(&self) -> bool {
        self.robots.iter().any(|r| r.status.fails())
    }

    /// The JSON report: its head (format, summary, time) pretty-printed, then each robot on
    /// a line of its own, written on every core and joined. A robot carries its whole
    /// table: pretty-printed, the report of 1,000 robots was 6.5 MB and a tenth of the
    /// batch's time; a line each is 3.8 MB, and `grep` or a line diff still finds a robot.
    pub fn to_json(&self) -> String {
        use rayon::prelude::*;
        let robots: Vec<String> = self
            .robots
            .par_iter()
            .map(|r| one_line(serde_json::to_string(r).expect("plain data serialises")))
            .collect();
        // the report without its robots, whose `"robots": []` closes it
        let head = self.clone_without_robots();
        let mut s = serde_json::to_string_pretty(&head).expect("plain data serialises");
        if !robots.is_empty() {
            let cut = s
                .rfind("[]")
                .expect("the empty robots list ends the report");
            s.truncate(cut);
            s.reserve(robots.iter().map(|r| r.len() + 8).sum());
            s.push('[');
            for (i, r) in robots.iter().enumerate() {
                s.push_str(if i == 0 { "\n    " } else { ",\n    " });
                s.push_str(r);
            }
            s.push_str("\n  ]\n}");
        }
        s.push('\n');
        s
    }

    fn clone_without_robots(&self) -> BatchReport {
        BatchReport {
            dhx: self.dhx.clone(),
            summary: self.summary.clone(),
            seconds: self.seconds,
            robots: Vec::new(),
        }
    }

    /// The JUnit XML report: one test case per robot; differences are failures, bad input
    /// and failed verification are errors.
    pub fn to_junit(&self) -> String {
        use quick_xml::Writer;
        use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        let s = &self.summary;
        let failures = s.differs + s.representation + s.missing;
        let errors = s.error + s.unverified;
        let (tests, fails, errs, time) = (
            s.total.to_string(),
            failures.to_string(),
            errors.to_string(),
            format!("{:.3}", self.seconds),
        );
        let mut ok = w
            .write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
            .is_ok();
        let mut suites = BytesStart::new("testsuites");
        suites.push_attribute(("name", "dhx batch"));
        let mut suite = BytesStart::new("testsuite");
        suite.push_attribute(("name", "dhx"));
        for (k, v) in [
            ("tests", &tests),
            ("failures", &fails),
            ("errors", &errs),
            ("time", &time),
        ] {
            suites.push_attribute((k, v.as_str()));
            suite.push_attribute((k, v.as_str()));
        }
        ok &= w.write_event(Event::Start(suites)).is_ok();
        ok &= w.write_event(Event::Start(suite)).is_ok();
        for r in &self.robots {
            let mut case = BytesStart::new("testcase");
            let t = format!("{:.3}", r.milliseconds / 1e3);
            case.push_attribute(("classname", "dhx"));
            case.push_attribute(("name", r.id.as_str()));
            case.push_attribute(("file", r.source.as_str()));
            case.push_attribute(("time", t.as_str()));
            let child = match r.status {
                Status::Pass | Status::Updated => None,
                Status::Differs | Status::Representation | Status::Missing => Some("failure"),
                Status::Error | Status::Unverified => Some("error"),
            };
            match child {
                None => ok &= w.write_event(Event::Empty(case)).is_ok(),
                Some(tag) => {
                    ok &= w.write_event(Event::Start(case)).is_ok();
                    let status = serde_json::to_value(r.status)
                        .ok()
                        .and_then(|v| v.as_str().map(String::from))
                        .unwrap_or_default();
                    let mut f = BytesStart::new(tag);
                    f.push_attribute(("type", status.as_str()));
                    f.push_attribute(("message", r.message.as_str()));
                    ok &= w.write_event(Event::Start(f)).is_ok();
                    ok &= w
                        .write_event(Event::Text(BytesText::new(&r.message)))
                        .is_ok();
                    ok &= w.write_event(Event::End(BytesEnd::new(tag))).is_ok();
                    ok &= w.write_event(Event::End(BytesEnd::new("testcase"))).is_ok();
                }
            }
        }
        ok &= w
            .write_event(Event::End(BytesEnd::new("testsuite")))
            .is_ok();
        ok &= w
            .write_event(Event::End(BytesEnd::new("testsuites")))
            .is_ok();
        debug_assert!(ok, "writing XML to memory does not fail");
        let mut s = String::from_utf8(w.into_inner()).expect("the writer writes UTF-8");
        s.push('\n');
        s
    }
}

/// A robot's compact JSON kept on one line for every reader: the line and paragraph
/// separators and NEL that JSON writes raw (inside strings; JSON's own syntax is ASCII) are
/// escaped, since Python's `str.splitlines` and some editors end lines at them.
fn one_line(json: String) -> String {
    const BREAKS: [(char, &str); 3] = [
        ('\u{2028}', "\\u2028"),
        ('\u{2029}', "\\u2029"),
        ('\u{85}', "\\u0085"),
    ];
    // their first bytes (E2 80 A8, E2 80 A9, C2 85), found by memchr: most robots have none
    if memchr::memchr2(0xE2, 0xC2, json.as_bytes()).is_none() {
        return json;
    }
    BREAKS
        .iter()
        .fold(json, |s, (b, escaped)| s.replace(*b, escaped))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BatchOptions, Tolerances, discover, run_batch};
    use std::path::PathBuf;

    /// The bundled robots' batch results, without expectations.
    fn bundled_results() -> Vec<RobotResult> {
        let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/robots");
        let robots = discover(&[assets]);
        assert!(robots.len() >= 8, "{}", robots.len());
        let opts = BatchOptions {
            config: dhx_extract::Config::default(),
            expect: None,
            update_expect: false,
            tolerances: Tolerances {
                length: 1e-9,
                angle: 1e-9,
            },
            jobs: 2,
            written_angles: false,
            base: None,
            tip: None,
            configs: Vec::new(),
            xacro_args: Vec::new(),
            package_path: Vec::new(),
        };
        run_batch(&robots, &opts, &|_| {}).expect("threads")
    }

    /// The report written robot by robot on every core is the report's own value, a robot a
    /// line: with real tables, an error whose message has a line
    /// break and quotes, one robot, and none.
    #[test]
    fn the_report_is_its_data_with_a_robot_a_line() {
        let mut results = bundled_results();
        assert!(results.iter().any(|r| r.table.is_some()));
        let mut odd = results[0].clone();
        odd.status = Status::Error;
        odd.message = "line one\nline \"two\"\t→ ünïcode\u{2028}para\u{2029}nel\u{85}end".into();
        odd.table = None;
        results.push(odd);
        for list in [results.clone(), results[..1].to_vec(), Vec::new()] {
            let report = BatchReport::new(list, 0.25);
            let text = report.to_json();
            // the same data as serde's whole value, the head as the pretty printer writes it
            let read: serde_json::Value = serde_json::from_str(&text).unwrap();
            assert_eq!(read, serde_json::to_value(&report).unwrap());
            let pretty = serde_json::to_string_pretty(&report.clone_without_robots()).unwrap();
            let head = pretty.trim_end_matches("[]\n}");
            assert!(text.starts_with(head));
            assert!(text.ends_with(if report.robots.is_empty() {
                "[]\n}\n"
            } else {
                "\n  ]\n}\n"
            }));
            // then a robot a line, in order, each the robot's compact JSON
            let lines: Vec<&str> = text[head.len()..].lines().collect();
            // no other line breaks, even those `str::lines` keeps in a line
            assert!(!text.contains(['\u{2028}', '\u{2029}', '\u{85}']));
            // `[`, the robots, `  ]`, `}` (an empty list is `[]` then `}`)
            let around = if report.robots.is_empty() { 2 } else { 3 };
            assert_eq!(lines.len() - around, report.robots.len());
            for (line, robot) in lines.iter().skip(1).zip(&report.robots) {
                let one: serde_json::Value =
                    serde_json::from_str(line.trim_start().trim_end_matches(',')).unwrap();
                assert_eq!(one, serde_json::to_value(robot).unwrap());
            }
        }
    }
}
