//! The files of `codegen` jobs (`export K = codegen(…)`): C header and source, Rust module,
//! JSON, MATLAB script. `dsl` keeps their text in the job's result (not serialized); this
//! module lists them, checks that each name is a plain file name that collides with nothing
//! else written to `--out DIR/`, and writes them there.

use std::path::{Path, PathBuf};

use dsl::report::{JobResult, Report, Status};

/// One generated file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportFile {
    /// The `codegen` job that produced it.
    pub job: String,
    /// File name, relative to the output directory.
    pub file: String,
    /// The file's text.
    pub contents: String,
}

/// Every generated file of the successful `codegen` jobs, in job order.
pub fn collect(report: &Report) -> Vec<ExportFile> {
    let mut out = Vec::new();
    for j in &report.jobs {
        if j.status != Status::Ok {
            continue;
        }
        if let Some(JobResult::Codegen(c)) = &j.result {
            // `files` gives the order a reader expects (by format); anything only in
            // `contents` follows.
            let mut names: Vec<&String> = c.files.values().collect();
            names.extend(c.contents.keys().filter(|k| !c.files.values().any(|f| f == *k)));
            for name in names {
                if let Some(text) = c.contents.get(name) {
                    out.push(ExportFile {
                        job: j.name.clone(),
                        file: name.clone(),
                        contents: text.clone(),
                    });
                }
            }
        }
    }
    out
}

/// Checks that `name` is a plain file name: not empty, no directory part, not `.`/`..`.
///
/// # Errors
/// A message naming the job and the file.
pub fn check_file_name(job: &str, name: &str) -> Result<(), String> {
    let bad = name.is_empty()
        || name == "."
        || name == ".."
        || name.contains(['/', '\\', '\0'])
        || Path::new(name).is_absolute();
    if bad { Err(format!("export `{job}`: `{name}` is not a plain file name")) } else { Ok(()) }
}

/// Checks every name of `files` and that none repeats another or one of `reserved` (the
/// report and plot files).
///
/// # Errors
/// The first bad or colliding name, with the jobs involved.
pub fn check_all(files: &[ExportFile], reserved: &[String]) -> Result<(), String> {
    for (k, f) in files.iter().enumerate() {
        check_file_name(&f.job, &f.file)?;
        if reserved.iter().any(|r| r.eq_ignore_ascii_case(&f.file)) {
            return Err(format!(
                "export `{}`: file `{}` would overwrite a report file; choose another `name:`",
                f.job, f.file
            ));
        }
        if let Some(g) = files[..k].iter().find(|g| g.file.eq_ignore_ascii_case(&f.file)) {
            return Err(format!(
                "exports `{}` and `{}` both write `{}`; give one a different `name:`",
                g.job, f.job, f.file
            ));
        }
    }
    Ok(())
}

/// Lines for stderr: per job, the files written to `dir`, or (without `dir`) where they
/// would go.
pub fn summary(files: &[ExportFile], dir: Option<&Path>) -> String {
    let mut jobs: Vec<&str> = Vec::new();
    for f in files {
        if !jobs.contains(&f.job.as_str()) {
            jobs.push(&f.job);
        }
    }
    let mut out = String::new();
    for job in jobs {
        let names: Vec<&str> =
            files.iter().filter(|f| f.job == job).map(|f| f.file.as_str()).collect();
        match dir {
            Some(d) => {
                let paths: Vec<String> =
                    names.iter().map(|n| d.join(n).display().to_string()).collect();
                out.push_str(&format!("export {job}: wrote {}\n", paths.join(", ")));
            }
            None => out.push_str(&format!(
                "export {job}: would write {} (not written: pass --out DIR)\n",
                names.join(", ")
            )),
        }
    }
    out
}

/// Writes `files` into `dir` (which exists); returns the paths.
///
/// # Errors
/// A bad or colliding name (see [`check_all`]), or the first I/O error with its path.
pub fn write(
    dir: &Path,
    files: &[ExportFile],
    reserved: &[String],
) -> Result<Vec<PathBuf>, String> {
    check_all(files, reserved)?;
    let mut written = Vec::new();
    for f in files {
        let p = dir.join(&f.file);
        std::fs::write(&p, &f.contents)
            .map_err(|e| format!("cannot write `{}`: {e}", p.display()))?;
        written.push(p);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(job: &str, name: &str) -> ExportFile {
        ExportFile { job: job.into(), file: name.into(), contents: format!("// {name}\n") }
    }

    #[test]
    fn names_must_be_plain_and_unique() {
        assert!(check_file_name("K", "K.c").is_ok());
        for bad in ["", ".", "..", "../K.c", "a/K.c", "a\\K.c", "/tmp/K.c"] {
            let e = check_file_name("K", bad).unwrap_err();
            assert!(e.contains("not a plain file name"), "{bad}: {e}");
        }
        let reserved = vec!["report.json".to_owned(), "st.svg".to_owned()];
        assert!(check_all(&[file("K", "K.c"), file("K", "K.h")], &reserved).is_ok());
        let e = check_all(&[file("report", "report.json")], &reserved).unwrap_err();
        assert!(e.contains("overwrite a report file"), "{e}");
        let e = check_all(&[file("A", "K.c"), file("B", "K.c")], &reserved).unwrap_err();
        assert!(e.contains("`A` and `B` both write `K.c`"), "{e}");
    }

    #[test]
    fn summary_with_and_without_dir() {
        let fs = [file("Kc", "Kc.c"), file("Kc", "Kc.h"), file("K2", "K2.rs")];
        let s = summary(&fs, None);
        assert_eq!(
            s,
            "export Kc: would write Kc.c, Kc.h (not written: pass --out DIR)\nexport K2: would write K2.rs (not written: pass --out DIR)\n"
        );
        let s = summary(&fs, Some(Path::new("out")));
        assert!(s.starts_with("export Kc: wrote out/Kc.c, out/Kc.h\n"), "{s}");
    }

    #[test]
    fn writes_into_dir() {
        let dir = std::env::temp_dir().join(format!("dkit-exports-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let paths = write(&dir, &[file("K", "K.c")], &[]).unwrap();
        assert_eq!(paths, [dir.join("K.c")]);
        assert_eq!(std::fs::read_to_string(dir.join("K.c")).unwrap(), "// K.c\n");
        assert!(write(&dir, &[file("K", "../K.c")], &[]).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
