//! The `aerostat` binary, driven as a user would: outputs, files, exit codes, error messages.

use assert_cmd::Command;
use predicates::prelude::*;
use std::path::Path;

fn aerostat() -> Command {
    Command::cargo_bin("aerostat").expect("binary built")
}

/// The command fails with exit 2, nothing on stdout, and `message` on stderr.
fn fails_with(args: &[&str], message: &str) {
    aerostat()
        .args(args)
        .assert()
        .code(2)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::contains(message));
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = aerostat().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn csv_header(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .next()
        .unwrap_or_default()
        .to_owned()
}

mod ascent {
    use super::*;

    #[test]
    fn prints_the_table_1_summary_by_default() {
        aerostat()
            .arg("ascent")
            .assert()
            .success()
            .stdout(predicate::str::contains(
                "D = 5 m, model hatasim, method continuous",
            ))
            .stdout(predicate::str::contains(
                "maximum altitude H_max           1052.1",
            ))
            .stdout(predicate::str::contains("no-wind maximum altitude"));
    }

    #[test]
    fn writes_the_path_csv_with_unit_suffixed_columns() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("path.csv");
        aerostat()
            .args(["ascent", "--method", "segments", "--out"])
            .arg(&out)
            .assert()
            .success();
        assert_eq!(
            csv_header(&out),
            "tether_length_m,altitude_m,drift_m,east_m,north_m,tension_top_n,tension_ground_n,stress_max_pa,deformed_length_m"
        );
        let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
        assert!(rows > 1000, "{rows} rows");
        // Nothing but the output is left in the folder.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn json_has_summary_and_path_with_the_documented_keys() {
        let v = json(&["ascent", "--json"]);
        // exactly the README's summary keys, each with a value (no null: a NaN would be one)
        let documented = [
            "diameter_m",
            "max_altitude_m",
            "max_length_m",
            "drift_at_max_length_m",
            "max_tension_n",
            "max_tension_altitude_m",
            "max_tension_length_m",
            "max_stress_pa",
            "min_safety_factor",
            "no_wind_max_altitude_m",
            "limit",
            "method",
            "model",
            "marches",
            "evaluations",
        ];
        let readme =
            std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
                .unwrap();
        let summary = v["summary"].as_object().unwrap();
        let mut keys: Vec<&str> = summary.keys().map(String::as_str).collect();
        keys.sort_unstable();
        let mut want = documented.to_vec();
        want.sort_unstable();
        assert_eq!(keys, want);
        for key in documented {
            assert!(readme.contains(&format!("`{key}`")), "README lacks {key}");
            let value = &summary[key];
            match key {
                "limit" | "method" | "model" => assert!(value.is_string(), "{key} = {value}"),
                _ => assert!(
                    value.as_f64().is_some_and(f64::is_finite),
                    "{key} = {value}"
                ),
            }
        }
        assert_eq!(v["summary"]["method"], "continuous");
        assert_eq!(v["summary"]["limit"], "tether_on_ground");
        let row = &v["path"][3];
        for key in [
            "tether_length_m",
            "altitude_m",
            "drift_m",
            "tension_top_n",
            "tension_ground_n",
            "stress_max_pa",
            "deformed_length_m",
        ] {
            assert!(row[key].is_f64(), "path row lacks {key}");
        }
    }

    #[test]
    fn the_paper_profile_is_selectable_and_recorded() {
        // no published number for the printed equations exists (the paper's are HATASIM's):
        // the segment march checks the continuum, to its discretisation (K = 0.1 m: a few cm)
        let v = json(&["ascent", "--json", "--model", "paper"]);
        assert_eq!(v["summary"]["model"], "paper");
        let h = v["summary"]["max_altitude_m"].as_f64().unwrap();
        let s = json(&[
            "ascent", "--json", "--model", "paper", "--method", "segments",
        ]);
        let h_segments = s["summary"]["max_altitude_m"].as_f64().unwrap();
        assert!((h - h_segments).abs() < 0.05, "{h} vs {h_segments}");
        let hatasim = json(&["ascent", "--json"])["summary"]["max_altitude_m"]
            .as_f64()
            .unwrap();
        assert!(h < hatasim, "the profile was not applied: {h} vs {hatasim}");
    }

    #[test]
    fn a_light_tether_rises_to_the_tropopause_and_says_so() {
        // 1 kg/m³ of tether (the lightest accepted) in 0.5 m/s: still lifting at 11 km
        let v = json(&[
            "ascent",
            "--json",
            "--tether-density-kg-per-m3",
            "1",
            "--wind-speed-m-per-s",
            "0.5",
        ]);
        let s = &v["summary"];
        assert_eq!(s["limit"], "tropopause");
        assert_eq!(
            s["max_altitude_m"], 11_000.0,
            "the model's top, the ground at sea level"
        );
        assert!(
            s.get("no_wind_max_altitude_m").is_none(),
            "no root below the tropopause"
        );
        let l = s["max_length_m"].as_f64().unwrap();
        assert!(l.is_finite() && l > 11_000.0 - 2.5, "{l}");
        let last = v["path"].as_array().unwrap().last().unwrap().clone();
        assert_eq!(last["altitude_m"], 11_000.0);
        aerostat()
            .args([
                "ascent",
                "--tether-density-kg-per-m3",
                "1",
                "--wind-speed-m-per-s",
                "0.5",
            ])
            .assert()
            .success()
            .stdout(predicate::str::contains("top of the troposphere model"))
            .stdout(predicate::str::contains("above the tropopause"));
    }

    #[test]
    fn a_config_file_and_flags_combine() {
        let dir = tempfile::tempdir().unwrap();
        let cfg = dir.path().join("c.toml");
        std::fs::write(
            &cfg,
            "[balloon]\ndiameter_m = 7.0\n[wind]\nreference_speed_m_per_s = 4.0\n",
        )
        .unwrap();
        let v = json(&[
            "ascent",
            "--json",
            "--config",
            cfg.to_str().unwrap(),
            "--diameter-m",
            "6",
        ]);
        assert_eq!(
            v["summary"]["diameter_m"], 6.0,
            "the flag wins over the file"
        );
        // the file's wind applies: the same as giving it as a flag, not the default 3 m/s
        let h = |v: &serde_json::Value| v["summary"]["max_altitude_m"].as_f64().unwrap();
        let flags = json(&[
            "ascent",
            "--json",
            "--diameter-m",
            "6",
            "--wind-speed-m-per-s",
            "4",
        ]);
        assert_eq!(h(&v), h(&flags));
        let default_wind = json(&["ascent", "--json", "--diameter-m", "6"]);
        assert!(
            h(&default_wind) > h(&v) + 1.0,
            "the file's wind was ignored"
        );
    }

    #[test]
    fn the_shipped_table_1_config_equals_the_defaults() {
        let shipped = json(&["ascent", "--json", "--config", "queries/table1.toml"]);
        let default = json(&["ascent", "--json"]);
        assert_eq!(shipped["summary"], default["summary"]);
    }
}

mod profile {
    use super::*;

    #[test]
    fn at_1000_m_matches_the_paper() {
        let v = json(&[
            "profile",
            "--length-m",
            "1000",
            "--json",
            "--method",
            "segments",
        ]);
        let s = &v["summary"];
        let h = s["altitude_m"].as_f64().unwrap();
        let x = s["drift_m"].as_f64().unwrap();
        let t = s["tension_top_n"].as_f64().unwrap();
        assert!((h - 863.5).abs() < 0.86, "{h}");
        assert!((x - 477.90).abs() < 0.48, "{x}");
        assert!((t - 537.99).abs() < 0.54, "{t}");
        for key in [
            "diameter_m",
            "tether_length_m",
            "tension_ground_n",
            "stress_max_pa",
            "deformed_length_m",
            "method",
            "model",
        ] {
            assert!(s.get(key).is_some(), "summary lacks {key}");
        }
        assert_eq!(v["nodes"].as_array().unwrap().len(), 10_001);
    }

    #[test]
    fn writes_the_node_table() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("nodes.csv");
        aerostat()
            .args([
                "profile",
                "--length-m",
                "500",
                "--node-spacing-m",
                "10",
                "-o",
            ])
            .arg(&out)
            .assert()
            .success();
        assert_eq!(
            csv_header(&out),
            "arc_length_m,drift_m,east_m,north_m,altitude_m,tension_n,angle_rad,stress_pa"
        );
        let text = std::fs::read_to_string(&out).unwrap();
        assert_eq!(text.lines().count(), 1 + 51);
        let last: Vec<f64> = text
            .lines()
            .last()
            .unwrap()
            .split(',')
            .map(|c| c.parse().unwrap())
            .collect();
        // anchor frame: the last node is the anchor itself, at (0, 0)
        assert!(
            (last[0] - 500.0).abs() < 1e-6 && last[1].abs() < 1e-9 && last[2].abs() < 1e-6,
            "{last:?}"
        );
        let first: Vec<f64> = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|c| c.parse().unwrap())
            .collect();
        assert!(
            first[0] == 0.0 && first[1] > 100.0,
            "the balloon end is downwind: {first:?}"
        );
    }

    #[test]
    fn nearest_step_is_for_segments_only() {
        aerostat()
            .args(["profile", "--length-m", "1000", "--nearest-step"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(
                "--nearest-step applies to --method segments only",
            ));
    }
}

mod bad_input {
    use super::*;

    #[test]
    fn negative_zero_nan_and_infinite_values_name_the_field() {
        fails_with(
            &["ascent", "--diameter-m", "-5"],
            "balloon.diameter_m = -5 is invalid: must be finite and within (0, 1000]",
        );
        fails_with(
            &["ascent", "--diameter-m", "0"],
            "balloon.diameter_m = 0 is invalid",
        );
        fails_with(
            &["ascent", "--tether-diameter-m", "NaN"],
            "tether.diameter_m = NaN is invalid",
        );
        fails_with(
            &["ascent", "--elastic-modulus-pa", "inf"],
            "tether.elastic_modulus_pa = inf is invalid",
        );
        fails_with(
            &["ascent", "--wind-speed-m-per-s", "-1"],
            "wind.reference_speed_m_per_s = -1 is invalid: must be finite and within [0, 100]",
        );
        fails_with(
            &["ascent", "--step-factor", "1.5"],
            "numerics.step_factor = 1.5 is invalid: must be within (0, 1)",
        );
    }

    #[test]
    fn a_balloon_too_small_to_lift_itself() {
        fails_with(
            &["ascent", "--diameter-m", "2"],
            "net lift -54.7 N at ground",
        );
        fails_with(
            &["profile", "--length-m", "10", "--diameter-m", "2.5"],
            "D must be ≥ 2.63 m for 10 kg",
        );
    }

    #[test]
    fn a_tether_too_heavy_to_leave_the_ground() {
        fails_with(
            // a 10 cm steel cable: 604 N/m against 579 N of lift
            &[
                "ascent",
                "--tether-density-kg-per-m3",
                "7850",
                "--tether-diameter-m",
                "0.1",
            ],
            "tether too heavy to leave the ground",
        );
    }

    #[test]
    fn a_length_beyond_l_max() {
        fails_with(
            &["profile", "--length-m", "2000"],
            "L_max for this balloon is 1657.",
        );
        fails_with(
            &["profile", "--length-m", "-3"],
            "tether_length_m = -3 is invalid",
        );
    }

    #[test]
    fn a_site_above_the_troposphere() {
        fails_with(
            &["ascent", "--ground-altitude-m", "12000"],
            "site.ground_altitude_m = 12000 is invalid",
        );
    }

    #[test]
    fn unknown_or_mistyped_toml_fields() {
        let dir = tempfile::tempdir().unwrap();
        let unknown = dir.path().join("unknown.toml");
        std::fs::write(&unknown, "[balloon]\ndiametre_m = 5.0\n").unwrap();
        fails_with(
            &["ascent", "--config", unknown.to_str().unwrap()],
            "unknown field `diametre_m`",
        );
        let mistyped = dir.path().join("mistyped.toml");
        std::fs::write(&mistyped, "[wind]\nreference_speed_m_per_s = \"fast\"\n").unwrap();
        fails_with(
            &["ascent", "--config", mistyped.to_str().unwrap()],
            "reference_speed_m_per_s",
        );
        fails_with(
            &["ascent", "--config", "/nonexistent/x.toml"],
            "cannot read /nonexistent/x.toml",
        );
    }

    #[test]
    fn an_unwritable_output_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("missing").join("path.csv");
        aerostat()
            .args(["ascent", "--out"])
            .arg(&out)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("path.csv"));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        // the write succeeds and the rename fails (the name is a directory): the temporary
        // file, written in full, is removed
        let taken = dir.path().join("path.csv");
        std::fs::create_dir(&taken).unwrap();
        for args in [
            &["ascent", "--out", "path.csv"][..],
            &["plot", "ascent", "-o", "path.csv.png"][..],
        ] {
            let target = dir.path().join(args[args.len() - 1]);
            std::fs::create_dir_all(&target).unwrap();
            aerostat()
                .current_dir(dir.path())
                .args(args)
                .assert()
                .code(2)
                .stderr(predicate::str::contains("cannot write"));
            let names: Vec<String> = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            assert!(
                names.iter().all(|n| !n.contains(".tmp-")),
                "a temporary file was left: {names:?}"
            );
            assert!(target.is_dir(), "the directory is untouched");
        }
    }

    #[test]
    fn an_unknown_flag_is_a_usage_error() {
        aerostat()
            .args(["ascent", "--diameter", "5"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--diameter-m"));
    }
}

#[test]
fn config_prints_toml_that_reads_back() {
    let out = aerostat()
        .args(["config", "--diameter-m", "6.5", "--model", "paper"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let c = aerostat::Config::from_toml_str(&text).unwrap();
    assert_eq!(c.balloon.diameter_m, 6.5);
    assert_eq!(c.model.profile, aerostat::config::ModelProfile::Paper);
}

mod verify {
    use super::*;

    #[test]
    fn prints_the_three_methods_and_their_gaps() {
        aerostat()
            .args(["verify", "--length-m", "800", "--elements", "20"])
            .assert()
            .success()
            .stdout(predicate::str::contains(
                "segments    continuous           fem",
            ))
            .stdout(predicate::str::contains("fem vs continuous"))
            .stdout(predicate::str::contains("20 elements"));
    }

    #[test]
    fn json_has_the_documented_keys() {
        let v = json(&["verify", "--length-m", "1000", "--json"]);
        for method in ["segments", "continuous", "fem"] {
            for key in ["altitude_m", "drift_m", "tension_top_n", "tension_ground_n"] {
                assert!(v["methods"][method][key].is_f64(), "{method}.{key}");
            }
        }
        for key in ["elements", "iterations", "residual_n"] {
            assert!(v["methods"]["fem"].get(key).is_some(), "fem.{key}");
        }
        assert!(v["max_shape_gap_m"].as_f64().unwrap() < 0.5);
        assert!(v["max_tension_gap_percent"].as_f64().unwrap() < 0.1);
    }

    #[test]
    fn bad_element_counts_and_lengths_are_errors() {
        aerostat()
            .args(["verify", "--length-m", "1000", "--elements", "0"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(
                "elements = 0 is invalid: must be an integer within [1, 2000]",
            ));
        aerostat()
            .args(["verify", "--length-m", "3000"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("L_max for this balloon is"));
    }
}

mod wind_profile {
    use super::*;

    fn file(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn csv_outputs_record_a_measured_profile_in_a_last_column() {
        let dir = tempfile::tempdir().unwrap();
        let site = file(
            dir.path(),
            "site.csv",
            "height_m,speed_m_per_s\n0,2\n100,4\n500,6\n",
        );
        let other = file(
            dir.path(),
            "other.csv",
            "height_m,speed_m_per_s\n0,2\n100,4\n500,7\n",
        );
        let label = |profile: &Path, out: &str| {
            let path = dir.path().join(out);
            aerostat()
                .args([
                    "envelope",
                    "--l-m",
                    "800",
                    "--wind-m-per-s",
                    "2,3",
                    "--wind-profile",
                ])
                .arg(profile)
                .arg("-o")
                .arg(&path)
                .assert()
                .success();
            let text = std::fs::read_to_string(&path).unwrap();
            let mut lines = text.lines();
            assert!(lines.next().unwrap().ends_with(",wind_profile"));
            let rows: Vec<String> = lines
                .map(|l| l.rsplit(',').next().unwrap().to_owned())
                .collect();
            assert_eq!(rows.len(), 2);
            assert_eq!(rows[0], rows[1]);
            rows[0].clone()
        };
        let a = label(&site, "a.csv");
        assert!(
            a.starts_with("table ") && a.contains("3 points fnv1a64="),
            "{a}"
        );
        assert_ne!(a, label(&other, "b.csv"), "another profile, another label");
        // the power law adds no column
        let plain = dir.path().join("plain.csv");
        aerostat()
            .args(["ascent", "-o"])
            .arg(&plain)
            .assert()
            .success();
        let text = std::fs::read_to_string(&plain).unwrap();
        assert!(!text.lines().next().unwrap().contains("wind_profile"));
    }

    #[test]
    fn a_measured_profile_from_a_file_or_a_config_flies_and_is_said_when_outflown() {
        let dir = tempfile::tempdir().unwrap();
        let csv = file(
            dir.path(),
            "site.csv",
            "height_m,speed_m_per_s\n0,2\n100,4\n500,6\n",
        );
        let out = aerostat()
            .args(["ascent", "--wind-profile"])
            .arg(&csv)
            .assert()
            .success();
        let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
        assert!(
            text.contains("above the profile's last point (500 m)"),
            "{text}"
        );
        // the same profile from a config file, the CSV relative to it, and inline
        let toml = file(
            dir.path(),
            "site.toml",
            "[wind]\nprofile = \"table\"\nprofile_file = \"site.csv\"\n",
        );
        let inline = file(
            dir.path(),
            "inline.toml",
            "[wind]\nprofile = \"table\"\nheights_m = [0, 100, 500]\nspeeds_m_per_s = [2, 4, 6]\n",
        );
        let json = |args: &[&str], path: &Path| {
            let o = aerostat()
                .args(args)
                .arg(path)
                .arg("--json")
                .output()
                .unwrap();
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            v["summary"]["max_altitude_m"].as_f64().unwrap()
        };
        let a = json(&["ascent", "--wind-profile"], &csv);
        assert_eq!(a, json(&["ascent", "--config"], &toml));
        assert_eq!(a, json(&["ascent", "--config"], &inline));
        assert_ne!(
            a,
            json(&["ascent", "--config"], &file(dir.path(), "p.toml", ""))
        );
        // `config` records the profile's points and file
        aerostat()
            .args(["config", "--config"])
            .arg(&toml)
            .assert()
            .success()
            .stdout(predicate::str::contains("profile = \"table\""))
            .stdout(predicate::str::contains("heights_m = [0.0, 100.0, 500.0]"))
            .stdout(predicate::str::contains("profile_file = \"site.csv\""));
    }

    #[test]
    fn json_outputs_record_a_measured_wind_and_say_nothing_of_the_power_law() {
        let dir = tempfile::tempdir().unwrap();
        let csv = file(
            dir.path(),
            "site.csv",
            "height_m,speed_m_per_s\n0,2\n100,4\n3000,9\n",
        );
        let json = |args: &[&str], table: bool| -> serde_json::Value {
            let mut cmd = aerostat();
            cmd.args(args).arg("--json");
            if table {
                cmd.arg("--wind-profile").arg(&csv);
            }
            let o = cmd.output().unwrap();
            assert!(
                o.status.code().is_some_and(|c| c <= 1),
                "{}",
                String::from_utf8_lossy(&o.stderr)
            );
            serde_json::from_slice(&o.stdout).unwrap()
        };
        for (args, at) in [
            (&["ascent"][..], "summary"),
            (&["profile", "--length-m", "500"][..], "summary"),
            (&["verify", "--length-m", "500", "--elements", "10"][..], ""),
        ] {
            let pick = |v: serde_json::Value| if at.is_empty() { v } else { v[at].clone() };
            let w = pick(json(args, true))["wind_profile"].clone();
            assert_eq!(w["profile"], "table", "{args:?}: {w}");
            assert_eq!(
                w["heights_m"],
                serde_json::json!([0.0, 100.0, 3000.0]),
                "{args:?}"
            );
            assert_eq!(
                w["speeds_m_per_s"],
                serde_json::json!([2.0, 4.0, 9.0]),
                "{args:?}"
            );
            assert!(w["profile_file"]
                .as_str()
                .is_some_and(|f| f.ends_with("site.csv")));
            assert!(
                pick(json(args, false)).get("wind_profile").is_none(),
                "{args:?}"
            );
        }
    }

    #[test]
    fn bad_profiles_are_errors_naming_the_row() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let flag = |name: &str, text: &str| file(d, name, text).to_str().unwrap().to_owned();
        let cases = [
            (
                flag("down.csv", "height_m,speed_m_per_s\n0,2\n100,4\n90,5\n"),
                "wind.heights_m[2] = 90 is invalid: must be strictly increasing: > 100 (profile row 3)",
            ),
            (
                flag("neg.csv", "height_m,speed_m_per_s\n0,2\n100,-4\n"),
                "wind.speeds_m_per_s[1] = -4 is invalid: must be finite and within [0, 150]",
            ),
            (
                flag("nan.csv", "height_m,speed_m_per_s\n0,NaN\n100,4\n"),
                "wind.speeds_m_per_s[0] = NaN is invalid",
            ),
            (
                flag("text.csv", "height_m,speed_m_per_s\n0,2\n100,x\n"),
                "row 2: speed_m_per_s = \"x\" is not a number",
            ),
            (
                flag("one.csv", "height_m,speed_m_per_s\n0,2\n"),
                "wind profile points = 1 is invalid: must be at least 2 (rows of height_m, \
                 speed_m_per_s)",
            ),
            (
                flag("empty.csv", "height_m,speed_m_per_s\n"),
                "wind profile points = 0 is invalid: must be at least 2",
            ),
            (
                flag("huge.csv", "height_m,speed_m_per_s\n0,2\n100,1e308\n"),
                "wind.speeds_m_per_s[1] = 1e308 is invalid: must be finite and within [0, 150]",
            ),
            (
                flag("cols.csv", "h,v\n0,2\n1,3\n"),
                "no column height_m (the columns are height_m,speed_m_per_s and optionally direction_deg",
            ),
        ];
        for (path, message) in &cases {
            fails_with(&["ascent", "--wind-profile", path], message);
        }
        fails_with(
            &[
                "ascent",
                "--wind-profile",
                &d.join("none.csv").to_string_lossy(),
            ],
            "cannot read",
        );
        let both = flag(
            "both.toml",
            "[wind]\nprofile = \"table\"\nprofile_file = \"neg.csv\"\nheights_m = [0, 1]\nspeeds_m_per_s = [1, 1]\n",
        );
        fails_with(
            &["ascent", "--config", &both],
            "gives both profile_file and heights_m",
        );
        let power = flag(
            "power.toml",
            "[wind]\nheights_m = [0, 1]\nspeeds_m_per_s = [1, 1]\n",
        );
        fails_with(&["ascent", "--config", &power], "wind.profile");
    }
}

#[test]
fn a_database_built_in_a_measured_wind_answers_questions_in_that_wind_only() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("site.csv");
    std::fs::write(&csv, "height_m,speed_m_per_s\n0,2\n100,4\n3000,9\n").unwrap();
    let db = dir.path().join("db.parquet");
    aerostat()
        .args([
            "build",
            "--d-min-m",
            "5",
            "--d-max-m",
            "7",
            "--d-step-m",
            "0.5",
        ])
        .args(["--length-samples", "11", "--wind-profile"])
        .arg(&csv)
        .arg("-o")
        .arg(&db)
        .assert()
        .success();
    // the same points through a config file that names the CSV relative to itself
    let toml = dir.path().join("site.toml");
    std::fs::write(
        &toml,
        "[wind]\nprofile = \"table\"\nprofile_file = \"site.csv\"\n",
    )
    .unwrap();
    aerostat()
        .args(["query", "--d-m", "6", "--l-m", "1000", "--db"])
        .arg(&db)
        .arg("--config")
        .arg(&toml)
        .assert()
        .success();
    // the power law is another wind: refused, naming the profile
    aerostat()
        .args(["query", "--d-m", "6", "--l-m", "1000", "--db"])
        .arg(&db)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "wind.profile = \"table\" (database) vs – (query)",
        ));
}

/// A build without the `polars` feature keeps `aerostat sql` and its help, and says in one line
/// how to get a build that runs it.
#[cfg(not(feature = "polars"))]
#[test]
fn sql_without_the_polars_feature_says_how_to_get_it() {
    let out = aerostat()
        .args(["sql", "SELECT count(*) FROM design"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    for w in [
        "`polars` feature",
        "cargo install --path . --features polars",
        "cargo run --release --features polars -- sql",
    ] {
        assert!(err.contains(w), "{w:?} in {err}");
    }
    aerostat()
        .args(["sql", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("--table <NAME=PATH>"))
        .stdout(predicate::str::contains(
            "Exit status: 0 with rows, 1 with an empty result",
        ));
}

#[test]
fn a_mix_of_profiles_is_named_with_the_switches_that_differ_in_every_output() {
    // hatasim with the six switches that separate it from the paper set to the paper's: it
    // computes the paper's numbers, and no output may call it plain `hatasim`
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("mix.toml");
    std::fs::write(
        &toml,
        "[model]\nprofile = \"hatasim\"\ngravity_m_per_s2 = 9.80665\n\
         atmosphere_exponents = \"printed\"\ntether_air = \"local\"\nwind_floor_m = 0.0\n\
         stop_rule = \"segment_centre\"\ncylinder_exponent = 0.6666666666666666\n",
    )
    .unwrap();
    let config = toml.to_str().unwrap();
    let switches = [
        "gravity_m_per_s2 = 9.80665",
        "atmosphere_exponents = printed",
        "tether_air = local",
        "wind_floor_m = 0",
        "stop_rule = segment_centre",
        "cylinder_exponent = 0.6666666666666666",
    ];
    let named = |text: &str, what: &str| {
        assert!(text.contains("hatasim with "), "{what}: {text}");
        for s in switches {
            assert!(text.contains(s), "{what} lacks {s}: {text}");
        }
    };
    // the report and the JSON, whose numbers are the paper profile's
    let report = aerostat()
        .args(["ascent", "--config", config])
        .output()
        .unwrap();
    named(&String::from_utf8_lossy(&report.stdout), "ascent report");
    let mix = json(&["ascent", "--config", config, "--json"]);
    named(mix["summary"]["model"].as_str().unwrap(), "ascent JSON");
    let paper = json(&["ascent", "--model", "paper", "--json"]);
    assert_eq!(paper["summary"]["model"], "paper");
    assert_eq!(
        mix["summary"]["max_altitude_m"],
        paper["summary"]["max_altitude_m"]
    );
    let profile = json(&["profile", "--config", config, "--length-m", "500", "--json"]);
    named(
        profile["summary"]["model"].as_str().unwrap(),
        "profile JSON",
    );
    // the CSV: a `model` column, the same on every row; a bare profile adds none
    let csv = dir.path().join("path.csv");
    aerostat()
        .args(["ascent", "--config", config, "--out"])
        .arg(&csv)
        .assert()
        .success();
    let mut rows = csv::Reader::from_path(&csv).unwrap();
    let column = rows.headers().unwrap().iter().position(|h| h == "model");
    let column = column.expect("a model column");
    for row in rows.records() {
        named(&row.unwrap()[column], "CSV row");
    }
    let bare = dir.path().join("bare.csv");
    aerostat()
        .args(["ascent", "--model", "paper", "--out"])
        .arg(&bare)
        .assert()
        .success();
    assert!(!csv_header(&bare).contains("model"));
    // the database's metadata
    let db = dir.path().join("mix.parquet");
    aerostat()
        .args([
            "build",
            "--config",
            config,
            "--d-min-m",
            "4",
            "--d-max-m",
            "5",
        ])
        .args(["--d-step-m", "1", "--length-samples", "3", "-o"])
        .arg(&db)
        .assert()
        .success();
    use parquet::file::reader::FileReader;
    let reader =
        parquet::file::reader::SerializedFileReader::new(std::fs::File::open(&db).unwrap())
            .unwrap();
    let kv = reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .unwrap();
    let model = kv.iter().find(|k| k.key == "aerostat.model");
    named(
        model
            .and_then(|k| k.value.as_deref())
            .expect("aerostat.model"),
        "database metadata",
    );
}
