//! Generated C and Rust controllers, compiled with the system's compilers and run on a
//! recorded input, against dkit's own simulation of the same discrete controller.
//!
//! The controller is the 4th-order K(s) of the robot paper's eq. 27 in a stable-sign
//! reading, −30(s+28.6)(s²+2.5s+1.8)/((s+5.2)(s+0.5)(s²+10.5s+116.2)), discretized at
//! ts = 1 ms. The reference is `statespace::time::lsim_with` on the discrete model (the exact
//! recursion). Tests skip, saying so on stderr, when `cc` or `rustc` is missing.

use std::path::PathBuf;
use std::process::Command;

use export::{
    AntiWindup, CodegenOptions, DiscretizeOptions, Precision, Realization, Saturation, discretize,
    generate_c, generate_rust, realize,
};
use faer::Mat;
use statespace::time::{Hold, LsimOptions, lsim_with};
use statespace::{Ss, Tf, poly::Poly, tf_to_ss};

const TS: f64 = 1e-3;
const SAMPLES: usize = 3000;

fn conv(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] += x * y;
        }
    }
    c
}

/// The continuous 4th-order controller (input `e`, output `tau`).
fn controller() -> Ss {
    let num: Vec<f64> = conv(&[1.0, 28.6], &[1.0, 2.5, 1.8]).iter().map(|x| -30.0 * x).collect();
    let den = conv(&conv(&[1.0, 5.2], &[1.0, 0.5]), &[1.0, 10.5, 116.2]);
    let tf = Tf::siso(Poly::new(num), Poly::new(den)).unwrap();
    tf_to_ss(&tf).unwrap().with_input_names(["e"]).unwrap().with_output_names(["tau"]).unwrap()
}

/// The discretized controller in the given realization.
fn discrete(kind: Realization) -> Ss {
    let rep = discretize(&controller(), TS, &DiscretizeOptions::default()).unwrap();
    assert!(rep.sample_time_ok, "{:?}", rep.warnings);
    let r = realize(&rep.discrete, kind).unwrap();
    assert_eq!(r.used, kind, "{:?}", r.fallback);
    r.system
}

/// A recorded input: two sines, a step and a deterministic pseudo-random sequence.
fn input() -> Vec<f64> {
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    (0..SAMPLES)
        .map(|k| {
            let t = k as f64 * TS;
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let noise = ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
            (2.0 * std::f64::consts::PI * 1.3 * t).sin()
                + 0.5 * (2.0 * std::f64::consts::PI * 17.0 * t).sin()
                + if t > 1.0 { 0.3 } else { 0.0 }
                + 0.2 * noise
        })
        .collect()
}

/// dkit's own simulation of the discrete controller (exact recursion).
fn reference(k: &Ss, y: &[f64]) -> Vec<f64> {
    let t: Vec<f64> = (0..y.len()).map(|i| i as f64 * TS).collect();
    let u = Mat::from_fn(y.len(), 1, |i, _| y[i]);
    let r = lsim_with(k, u.as_ref(), &t, &LsimOptions { x0: None, hold: Hold::Zoh }).unwrap();
    (0..y.len()).map(|i| r.y[(i, 0)]).collect()
}

/// The recursion with saturation and back-calculation, in plain f64 (reference for the
/// saturated code).
fn reference_saturated(k: &Ss, y: &[f64], lo: f64, hi: f64, l: &Mat<f64>) -> Vec<f64> {
    let n = k.nstates();
    let mut x = Mat::<f64>::zeros(n, 1);
    let mut out = Vec::with_capacity(y.len());
    for &yk in y {
        let v = (k.c() * &x)[(0, 0)] + k.d()[(0, 0)] * yk;
        let w = v.clamp(lo, hi);
        let mut xn = k.a() * &x;
        for i in 0..n {
            xn[(i, 0)] += k.b()[(i, 0)] * yk + l[(i, 0)] * (w - v);
        }
        x = xn;
        out.push(w);
    }
    out
}

fn tool_available(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok_and(|o| o.status.success())
}

#[allow(clippy::print_stderr)] // a skipped test must say why
fn skip(tool: &str) {
    eprintln!("SKIPPED: `{tool}` is not available on this machine");
}

struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        let p = std::env::temp_dir().join(format!("dkit-export-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn write_input(dir: &TempDir, y: &[f64]) -> PathBuf {
    let text: String = y.iter().map(|v| format!("{v:e}\n")).collect();
    let p = dir.path("input.txt");
    std::fs::write(&p, text).unwrap();
    p
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn parse_outputs(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|s| s.parse::<f64>().unwrap()).collect()
}

/// max |got − want| / max |want|.
fn relative_error(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let err = got.iter().zip(want).fold(0.0_f64, |m, (g, w)| m.max((g - w).abs()));
    err / scale
}

const C_DRIVER: &str = r#"#include <stdio.h>
#include "NAME.h"

int main(int argc, char **argv)
{
    FILE *f;
    struct NAME_state s;
    REAL y[UPPER_NY];
    REAL u[UPPER_NU];
    double tmp;
    int i;
    if (argc < 2) {
        return 2;
    }
    f = fopen(argv[1], "r");
    if (!f) {
        return 3;
    }
    NAME_init(&s);
    for (;;) {
        for (i = 0; i < UPPER_NY; ++i) {
            if (fscanf(f, "%lf", &tmp) != 1) {
                fclose(f);
                return 0;
            }
            y[i] = (REAL)tmp;
        }
        NAME_step(&s, y, u);
        for (i = 0; i < UPPER_NU; ++i) {
            printf(i ? " %.17e" : "%.17e", (double)u[i]);
        }
        printf("\n");
    }
}
"#;

fn run_c(k: &Ss, opts: &CodegenOptions, y: &[f64], tag: &str) -> Vec<f64> {
    let dir = TempDir::new(tag);
    let code = generate_c(k, opts).unwrap();
    std::fs::write(dir.path(&code.header_name), &code.header).unwrap();
    std::fs::write(dir.path(&code.source_name), &code.source).unwrap();
    let up = opts.name.to_ascii_uppercase();
    let real = if opts.precision == Precision::Single { "float" } else { "double" };
    let driver = C_DRIVER.replace("UPPER", &up).replace("NAME", &opts.name).replace("REAL", real);
    std::fs::write(dir.path("driver.c"), driver).unwrap();
    let exe = dir.path("driver");
    run(Command::new("cc")
        .args(["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2", "-o"])
        .arg(&exe)
        .arg(dir.path("driver.c"))
        .arg(dir.path(&code.source_name)));
    let input = write_input(&dir, y);
    parse_outputs(&run(Command::new(&exe).arg(input)))
}

const RUST_DRIVER: &str = r#"use std::io::Write;
use ctrl_lib::NAME::{Real, State, M, P};

fn main() {
    let path = std::env::args().nth(1).expect("input file");
    let text = std::fs::read_to_string(path).expect("readable input");
    let vals: Vec<f64> = text.split_whitespace().map(|s| s.parse().expect("a number")).collect();
    let mut st = State::new();
    let mut out = String::new();
    for chunk in vals.chunks_exact(P) {
        let mut y = [0.0 as Real; P];
        for i in 0..P {
            y[i] = chunk[i] as Real;
        }
        let mut u = [0.0 as Real; M];
        st.step(&y, &mut u);
        let line: Vec<String> = u.iter().map(|v| format!("{:e}", *v as f64)).collect();
        out.push_str(&line.join(" "));
        out.push('\n');
    }
    std::io::stdout().write_all(out.as_bytes()).expect("stdout");
}
"#;

fn run_rust(k: &Ss, opts: &CodegenOptions, y: &[f64], tag: &str) -> Vec<f64> {
    let dir = TempDir::new(tag);
    let code = generate_rust(k, opts).unwrap();
    std::fs::write(dir.path(&code.file_name), &code.source).unwrap();
    // The module inside a `#![no_std]` library proves it needs nothing from `std`.
    let lib = format!("#![no_std]\n#[path = \"{}\"]\npub mod {};\n", code.file_name, opts.name);
    std::fs::write(dir.path("lib.rs"), lib).unwrap();
    run(Command::new("rustc")
        .args([
            "--edition",
            "2021",
            "-O",
            "-D",
            "warnings",
            "--crate-type",
            "rlib",
            "--crate-name",
            "ctrl_lib",
            "--out-dir",
        ])
        .arg(&dir.0)
        .arg(dir.path("lib.rs")));
    std::fs::write(dir.path("main.rs"), RUST_DRIVER.replace("NAME", &opts.name)).unwrap();
    let exe = dir.path("driver");
    let rlib = dir.path("libctrl_lib.rlib");
    run(Command::new("rustc")
        .args(["--edition", "2021", "-O", "-o"])
        .arg(&exe)
        .arg("--extern")
        .arg(format!("ctrl_lib={}", rlib.display()))
        .arg(dir.path("main.rs")));
    let input = write_input(&dir, y);
    parse_outputs(&run(Command::new(&exe).arg(input)))
}

fn options(name: &str, precision: Precision) -> CodegenOptions {
    CodegenOptions {
        name: name.into(),
        precision,
        provenance: vec![
            "K(s) of the robot paper, eq. 27 (stable-sign reading), ZOH at 1 ms".into(),
        ],
        ..Default::default()
    }
}

fn check_c(kind: Realization, precision: Precision, tol: f64, tag: &str) {
    if !tool_available("cc") {
        return skip("cc");
    }
    let k = discrete(kind);
    let y = input();
    let got = run_c(&k, &options("kmu", precision), &y, tag);
    let err = relative_error(&got, &reference(&k, &y));
    assert!(err <= tol, "C {kind:?} {precision:?}: relative error {err:e} > {tol:e}");
}

fn check_rust(kind: Realization, precision: Precision, tol: f64, tag: &str) {
    if !tool_available("rustc") {
        return skip("rustc");
    }
    let k = discrete(kind);
    let y = input();
    let got = run_rust(&k, &options("kmu", precision), &y, tag);
    let err = relative_error(&got, &reference(&k, &y));
    assert!(err <= tol, "Rust {kind:?} {precision:?}: relative error {err:e} > {tol:e}");
}

#[test]
fn c_double_modal_matches_lsim() {
    check_c(Realization::Modal, Precision::Double, 1e-9, "c-double-modal");
}

#[test]
fn c_double_balanced_matches_lsim() {
    check_c(Realization::Balanced, Precision::Double, 1e-9, "c-double-balanced");
}

#[test]
fn c_float_matches_lsim() {
    check_c(Realization::Modal, Precision::Single, 1e-4, "c-float-modal");
}

#[test]
fn rust_double_matches_lsim() {
    check_rust(Realization::Modal, Precision::Double, 1e-9, "rust-double-modal");
}

#[test]
fn rust_float_matches_lsim() {
    check_rust(Realization::Balanced, Precision::Single, 1e-4, "rust-float-balanced");
}

#[test]
fn saturation_and_anti_windup_match_reference_recursion() {
    let k = discrete(Realization::Modal);
    let y = input();
    let (lo, hi) = (-2.0, 1.5);
    // Back-calculation through the input channel: x ← Ax + B(y − 0.05(u_sat − u)); the
    // controller's gain is negative (K(0) ≈ −5.1), so this sign keeps the inner loop
    // 1 − 0.05·K well away from zero.
    let l = Mat::from_fn(k.nstates(), 1, |i, _| -0.05 * k.b()[(i, 0)]);
    let want = reference_saturated(&k, &y, lo, hi, &l);
    let lin = reference(&k, &y);
    let (umin, umax) =
        lin.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(
        want.iter().all(|w| w.is_finite()) && want.contains(&hi) && want.contains(&lo),
        "input must saturate: linear output in [{umin}, {umax}]"
    );
    let plain = reference_saturated(&k, &y, lo, hi, &Mat::zeros(k.nstates(), 1));
    assert!(relative_error(&plain, &want) > 1e-3, "the anti-windup gain must change the response");
    let opts = CodegenOptions {
        saturation: Some(Saturation { lower: vec![lo], upper: vec![hi] }),
        anti_windup: Some(AntiWindup { gain: l }),
        ..options("ksat", Precision::Double)
    };
    if tool_available("cc") {
        let got = run_c(&k, &opts, &y, "c-sat");
        assert!(relative_error(&got, &want) <= 1e-9);
    } else {
        skip("cc");
    }
    if tool_available("rustc") {
        let got = run_rust(&k, &opts, &y, "rust-sat");
        assert!(relative_error(&got, &want) <= 1e-9);
    } else {
        skip("rustc");
    }
}

#[test]
fn static_gain_controller_compiles_and_runs() {
    let k = Ss::new_discrete(
        Mat::zeros(0, 0),
        Mat::zeros(0, 2),
        Mat::zeros(1, 0),
        faer::mat![[2.0, -1.0]],
        TS,
    )
    .unwrap();
    let y: Vec<f64> = (0..20).map(|i| i as f64 * 0.25).collect();
    let want: Vec<f64> = y.chunks(2).map(|c| 2.0 * c[0] - c[1]).collect();
    if tool_available("cc") {
        let got = run_c(&k, &options("kgain", Precision::Double), &y, "c-gain");
        assert_eq!(got, want);
    }
    if tool_available("rustc") {
        let got = run_rust(&k, &options("kgain", Precision::Double), &y, "rust-gain");
        assert_eq!(got, want);
    }
}
