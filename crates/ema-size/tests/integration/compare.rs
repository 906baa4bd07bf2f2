//! `ema-size compare` as a CI job runs it: exit 0 when every variable stays in its tube, 3 with
//! the variables and times that leave it (and their plots), 2 for input it cannot judge.

use std::path::Path;

use crate::common::{ema_size, output as out, temp};

/// A damped step response in ema-size's own result.csv layout, `bump` added on [0.4, 0.41] s.
fn write_run(path: &Path, bump: f64) {
    let mut s = String::from("\"time\",\"theta\",\"motor_current\"\n");
    for k in 0..=1500 {
        let t = k as f64 * 1e-3;
        let theta = 30f64.to_radians() * (1.0 - (-5.0 * t).exp() * (12.0 * t).cos());
        let extra = if (0.4..=0.41 + 1e-9).contains(&t) {
            bump
        } else {
            0.0
        };
        s += &format!("{t:?},{:?},{:?}\n", theta + extra, 30.0 * (-3.0 * t).exp());
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn exit_codes_and_what_compare_says() {
    let d = temp("compare-cli");
    let (reference, same, bad) = (d.join("ref.csv"), d.join("same.csv"), d.join("bad.csv"));
    write_run(&reference, 0.0);
    write_run(&same, 0.0);
    write_run(&bad, 0.01);
    let arg = |p: &Path| p.to_str().unwrap().to_string();

    let o = ema_size(&["compare", &arg(&same), &arg(&reference)]);
    assert_eq!(o.status.code(), Some(0), "{}", out(&o));
    assert!(out(&o).contains("2 of 2 variables inside"), "{}", out(&o));
    assert!(
        !d.join("same-compare").exists(),
        "no plots when all is inside"
    );

    let o = ema_size(&["compare", &arg(&bad), &arg(&reference)]);
    assert_eq!(o.status.code(), Some(3), "{}", out(&o));
    let text = out(&o);
    assert!(text.contains("theta") && text.contains("OUTSIDE"), "{text}");
    assert!(text.contains("outside at t = 0.4 .. 0.41 s"), "{text}");
    assert!(text.contains("outside the tube: theta"), "{text}");
    for f in ["theta.svg", "theta.png"] {
        assert!(d.join("bad-compare").join(f).exists(), "{f}");
    }
    // a looser tube for theta takes it in; --variables limits what is judged
    let o = ema_size(&[
        "compare",
        &arg(&bad),
        &arg(&reference),
        "--value-tolerance",
        "theta=0.02",
        "--out",
        &arg(&d.join("loose")),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", out(&o));
    let o = ema_size(&[
        "compare",
        &arg(&bad),
        &arg(&reference),
        "--variables",
        "motor_current",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", out(&o));
    assert!(out(&o).contains("1 of 1 variables inside"));

    // input it cannot judge
    for args in [
        vec![
            "compare".to_string(),
            arg(&d.join("missing.csv")),
            arg(&reference),
        ],
        vec![
            "compare".into(),
            arg(&same),
            arg(&reference),
            "--value-tolerance".into(),
            "theta".into(),
        ],
        vec![
            "compare".into(),
            arg(&same),
            arg(&reference),
            "--tolerance=-1".into(),
        ],
        vec![
            "compare".into(),
            arg(&same),
            arg(&reference),
            "--variables".into(),
            "phi".into(),
        ],
    ] {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = ema_size(&refs);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", out(&o));
    }
}
