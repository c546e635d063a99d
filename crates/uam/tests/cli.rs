//! The `uam` command line: output files, the `summary.json` contract, CSV
//! columns, clean errors on bad input.

use std::path::PathBuf;
use std::process::Command;

fn uam() -> Command {
    Command::new(env!("CARGO_BIN_EXE_uam"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("uam-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn run_writes_the_csv_and_the_summary_contract() {
    let out = tmp("run");
    let o = uam()
        .args(["run", "step", "--config", "uam-fixed", "--seed", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.contains("| step | uam-fixed |"), "{table}");

    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1);
    let r = &runs[0];
    assert_eq!(r["scenario"], "step");
    assert_eq!(r["config"], "uam-fixed");
    for key in ["pos_err_rms_m", "pos_err_max_m", "att_err_rms_deg", "att_err_max_deg"] {
        assert_eq!(r[key].as_array().unwrap().len(), 3, "{key}");
    }
    assert!(r["t_end_s"].is_f64());
    // Traditional INDI on the UAM loses control: a time, no deviation at 22 s, no settling.
    let lost = r["lost_control_at_s"].as_f64().unwrap();
    assert!(r["pos_dev_at_22s_m"].is_null() && r["adapt_settle_s"].is_null());

    let csv = std::fs::read_to_string(out.join("step_uam-fixed.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "time",
        "ref.pE",
        "ref.theta",
        "arm.q1_cmd",
        "truth.pE",
        "truth.psi",
        "truth.r_off.x",
        "truth.mass",
        "cmd.omega1",
        "ctrl.K11",
        "ctrl.Ghat_inv_11",
        "truth.Ginv_55",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // One row per controller step (500 Hz) from 0 up to the loss of control.
    assert_eq!(rows.len(), (lost / 0.002).round() as usize + 1);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert_eq!(rows[1][0], 0.002);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_input_gives_a_clear_error() {
    let out = tmp("bad");
    let o = uam()
        .args(["run", "helix", "--config", "nope", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("invalid value 'nope'"));
    let o = uam()
        .args([
            "run",
            "helix",
            "--config",
            "uam-adaptive",
            "--adaptation-start",
            "-1",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let params = std::env::temp_dir().join(format!("uam-cli-{}-bad.json", std::process::id()));
    std::fs::write(&params, r#"{"vehicle": {"mass": -5}}"#).unwrap();
    let o = uam()
        .args(["run", "helix", "--config", "uam-adaptive", "--plant-params"])
        .arg(&params)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("vehicle.mass"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_file(&params);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn effectiveness_reports_the_tables() {
    let o = uam().arg("effectiveness").output().unwrap();
    assert!(o.status.success());
    let s = String::from_utf8(o.stdout).unwrap();
    assert!(s.contains("Paper Table 1") && s.contains("Paper Table 2") && s.contains("G⁻¹42 = −G⁻¹22"));
}
