//! The robot's reduced μ controller, exported by the `export` binding of
//! `dsl-examples/robot/robot.mu`, compiled and run (issue #11).
//!
//! The design part of `robot.mu` (plant, weights, `musyn`, `hankelmr(Km, order: 4)`) runs
//! through the `dsl` library with its own `export` line, once in double and once in single
//! precision. The generated C (system `cc`, C99, `-Werror`) and Rust (`rustc`, inside a
//! `#![no_std]` library) are compiled and run on a recorded controller input; their outputs
//! must match dkit's own simulation (`statespace::time::lsim_with`, the exact recursion) of
//! the controller discretized independently by `statespace::time::c2d` (Tustin, ts = 1 ms): to
//! 1e-9 (double) and 1e-4 (float), relative to the largest output. The exported discrete JSON
//! is checked against the same discretization. Tests skip, saying so on stderr, when `cc` or
//! `rustc` is missing.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use dkit::dsl;
use dkit::dsl::report::JobResult;
use dkit::statespace::Ss;
use dkit::statespace::time::{Discretization, Hold, LsimOptions, c2d, lsim_with};
use faer::Mat;
use serde_json::Value;

const TS: f64 = 1e-3;
const SAMPLES: usize = 4000;

/// What the `.mu` run produced: the continuous reduced controller and the generated files of
/// the double (`Kd`) and single (`Kf`) exports.
struct Exported {
    kr: Ss,
    files: BTreeMap<String, String>,
}

fn matrix(v: &Value) -> Mat<f64> {
    let rows = v.as_array().expect("rows");
    let ncols = rows.first().and_then(Value::as_array).map_or(0, Vec::len);
    Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j].as_f64().expect("a number"))
}

fn ss_of(v: &Value, ts: Option<f64>) -> Ss {
    let (a, b, c, d) = (matrix(&v["a"]), matrix(&v["b"]), matrix(&v["c"]), matrix(&v["d"]));
    // Empty `a` (no states) needs its shape from b and c.
    let n = b.nrows();
    let a = if a.nrows() == 0 { Mat::zeros(n, n) } else { a };
    match ts {
        Some(ts) => Ss::new_discrete(a, b, c, d, ts).expect("a discrete model"),
        None => Ss::new(a, b, c, d).expect("a model"),
    }
}

/// The design lines of robot.mu (up to the reduced controller) with two export bindings.
fn source() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("dsl-examples/robot/robot.mu");
    let text = std::fs::read_to_string(path).expect("robot.mu");
    let mut src = String::new();
    for line in text.lines() {
        src.push_str(line);
        src.push('\n');
        if line.starts_with("design Kr") {
            break;
        }
    }
    let export = text
        .lines()
        .find(|l| l.starts_with("export Kc = codegen(Kr"))
        .expect("robot.mu exports the reduced controller as Kc");
    assert!(export.contains("ts: 0.001") && export.contains("\"tustin\""), "{export}");
    src.push_str(&export.replacen("export Kc", "export Kd", 1));
    src.push('\n');
    src.push_str(&export.replacen("export Kc", "export Kf", 1).replace("\"double\"", "\"single\""));
    src.push('\n');
    src
}

fn exported() -> &'static Exported {
    static CELL: OnceLock<Exported> = OnceLock::new();
    CELL.get_or_init(|| {
        let src = source();
        let analysis = dsl::analyze(&src);
        let errors: Vec<String> = analysis
            .diagnostics
            .iter()
            .filter(|d| d.severity == dsl::Severity::Error)
            .map(|d| d.message.clone())
            .collect();
        assert!(errors.is_empty(), "{errors:?}");
        let out = dsl::run_program(&analysis, "robot-export", &dsl::eval::NoLoader, &|_| {});
        let mut files = BTreeMap::new();
        let mut kr = None;
        for job in &out.report.jobs {
            assert!(job.error.is_none(), "{}: {:?}", job.name, job.error);
            match (&job.name[..], &job.result) {
                ("Kd" | "Kf", Some(JobResult::Codegen(c))) => files.extend(c.contents.clone()),
                ("Kr", Some(r)) => {
                    let v = serde_json::to_value(r).expect("serializable");
                    kr = Some(ss_of(&v["system"], None));
                }
                _ => {}
            }
        }
        Exported { kr: kr.expect("the reduced controller"), files }
    })
}

/// The controller discretized independently of the export crate.
fn discrete(kr: &Ss) -> Ss {
    c2d(kr, TS, Discretization::Tustin { prewarp: None }).expect("c2d")
}

/// A recorded controller input (the tracking error e): a decaying step, two sines and a
/// deterministic pseudo-random sequence, as a drive would see.
fn input() -> Vec<f64> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..SAMPLES)
        .map(|k| {
            let t = k as f64 * TS;
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            let noise = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let step = if t >= 0.5 { 0.8 * (-(t - 0.5) / 0.6).exp() } else { 0.0 };
            step + 0.05 * (2.0 * std::f64::consts::PI * 0.7 * t).sin()
                + 0.02 * (2.0 * std::f64::consts::PI * 23.0 * t).sin()
                + 0.01 * noise
        })
        .collect()
}

fn reference(k: &Ss, e: &[f64]) -> Vec<f64> {
    let t: Vec<f64> = (0..e.len()).map(|i| i as f64 * TS).collect();
    let u = Mat::from_fn(e.len(), 1, |i, _| e[i]);
    let r = lsim_with(k, u.as_ref(), &t, &LsimOptions { x0: None, hold: Hold::Zoh }).expect("lsim");
    (0..e.len()).map(|i| r.y[(i, 0)]).collect()
}

/// max |got − want| / max |want|.
fn relative_error(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "sample counts");
    let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    got.iter().zip(want).fold(0.0_f64, |m, (g, w)| m.max((g - w).abs())) / scale
}

fn has(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok_and(|o| o.status.success())
}

#[allow(clippy::print_stderr)] // a skipped test says why
fn skipped(tool: &str) {
    eprintln!("SKIPPED: `{tool}` is not available on this machine");
}

/// A fresh scratch folder, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let p =
            std::env::temp_dir().join(format!("dkit-export-robot-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("scratch folder");
        Scratch(p)
    }
    fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.file(name);
        std::fs::write(&p, text).expect("writable scratch");
        p
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().expect("the command starts");
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 output")
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|s| s.parse().expect("a number")).collect()
}

fn input_file(dir: &Scratch, e: &[f64]) -> PathBuf {
    dir.write("input.txt", &e.iter().map(|v| format!("{v:e}\n")).collect::<String>())
}

/// Compiles the generated `<name>.c` with a driver reading one input per line and printing
/// the controller output of every step.
fn run_c(name: &str, real: &str, e: &[f64]) -> Vec<f64> {
    let ex = exported();
    let dir = Scratch::new(&format!("c-{name}"));
    let (h, c) = (format!("{name}.h"), format!("{name}.c"));
    dir.write(&h, &ex.files[&h]);
    dir.write(&c, &ex.files[&c]);
    let up = name.to_ascii_uppercase();
    let driver = format!(
        "#include <stdio.h>\n#include \"{h}\"\nint main(int argc, char **argv) {{\n  struct {name}_state s;\n  {real} y[{up}_NY], u[{up}_NU];\n  double v;\n  FILE *f;\n  if (argc < 2 || !(f = fopen(argv[1], \"r\"))) return 2;\n  {name}_init(&s);\n  while (fscanf(f, \"%lf\", &v) == 1) {{\n    y[0] = ({real})v;\n    {name}_step(&s, y, u);\n    printf(\"%.17e\\n\", (double)u[0]);\n  }}\n  fclose(f);\n  return 0;\n}}\n"
    );
    let drv = dir.write("driver.c", &driver);
    let exe = dir.file("driver");
    run(Command::new("cc")
        .args(["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2", "-o"])
        .arg(&exe)
        .arg(&drv)
        .arg(dir.file(&c))
        .arg("-lm"));
    numbers(&run(Command::new(&exe).arg(input_file(&dir, e))))
}

/// Compiles the generated `<name>.rs` as a module of a `#![no_std]` library, and a driver
/// against it.
fn run_rust(name: &str, e: &[f64]) -> Vec<f64> {
    let ex = exported();
    let dir = Scratch::new(&format!("rust-{name}"));
    let file = format!("{name}.rs");
    dir.write(&file, &ex.files[&file]);
    let module = name.to_ascii_lowercase();
    let lib = dir.write(
        "lib.rs",
        &format!(
            "#![no_std]\n#![allow(non_snake_case)]\n#[path = \"{file}\"]\npub mod {module};\n"
        ),
    );
    run(Command::new("rustc")
        .args(["--edition", "2021", "-O", "--crate-type", "rlib", "--crate-name", "ctrl"])
        .arg("--out-dir")
        .arg(&dir.0)
        .arg(&lib));
    let main = dir.write(
        "main.rs",
        &format!(
            "use ctrl::{module}::{{Real, State, M, P}};\nfn main() {{\n  let path = std::env::args().nth(1).expect(\"input\");\n  let text = std::fs::read_to_string(path).expect(\"read\");\n  let mut st = State::new();\n  for v in text.split_whitespace() {{\n    let y = [v.parse::<f64>().expect(\"number\") as Real; P];\n    let mut u = [0.0 as Real; M];\n    st.step(&y, &mut u);\n    println!(\"{{:e}}\", u[0] as f64);\n  }}\n}}\n"
        ),
    );
    let exe = dir.file("driver");
    run(Command::new("rustc")
        .args(["--edition", "2021", "-O", "-o"])
        .arg(&exe)
        .arg("--extern")
        .arg(format!("ctrl={}", dir.file("libctrl.rlib").display()))
        .arg(&main));
    numbers(&run(Command::new(&exe).arg(input_file(&dir, e))))
}

#[test]
fn exported_files_describe_the_reduced_controller() {
    let ex = exported();
    assert_eq!(ex.kr.nstates(), 4, "hankelmr(Km, order: 4)");
    for f in ["Kd.c", "Kd.h", "Kd.rs", "Kd.json", "Kf.c", "Kf.h", "Kf.rs"] {
        assert!(ex.files.contains_key(f), "missing {f}; have {:?}", ex.files.keys());
    }
    // The exported discrete model (after its balanced realization) has the input-output
    // behaviour of the independent Tustin discretization.
    let json: Value = serde_json::from_str(&ex.files["Kd.json"]).expect("JSON");
    let ts = json["ts"].as_f64().expect("ts");
    assert!((ts - TS).abs() < 1e-15);
    let kd = ss_of(&json, Some(ts));
    assert_eq!(kd.nstates(), 4);
    let e = input();
    let err = relative_error(&reference(&kd, &e), &reference(&discrete(&ex.kr), &e));
    assert!(err < 1e-9, "exported discrete model vs c2d(Kr): {err:e}");
}

#[test]
fn c_double_matches_lsim() {
    if !has("cc") {
        return skipped("cc");
    }
    let e = input();
    let want = reference(&discrete(&exported().kr), &e);
    let err = relative_error(&run_c("Kd", "double", &e), &want);
    assert!(err <= 1e-9, "C double: relative error {err:e}");
}

#[test]
fn c_float_matches_lsim() {
    if !has("cc") {
        return skipped("cc");
    }
    let e = input();
    let want = reference(&discrete(&exported().kr), &e);
    let err = relative_error(&run_c("Kf", "float", &e), &want);
    assert!(err <= 1e-4, "C float: relative error {err:e}");
}

#[test]
fn rust_double_matches_lsim() {
    if !has("rustc") {
        return skipped("rustc");
    }
    let e = input();
    let want = reference(&discrete(&exported().kr), &e);
    let err = relative_error(&run_rust("Kd", &e), &want);
    assert!(err <= 1e-9, "Rust double: relative error {err:e}");
}

#[test]
fn rust_float_matches_lsim() {
    if !has("rustc") {
        return skipped("rustc");
    }
    let e = input();
    let want = reference(&discrete(&exported().kr), &e);
    let err = relative_error(&run_rust("Kf", &e), &want);
    assert!(err <= 1e-4, "Rust float: relative error {err:e}");
}
