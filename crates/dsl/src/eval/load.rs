//! `load(…)`: real matrices from CSV files and MATLAB v5 `.mat` files.
//!
//! The bytes come from a [`Loader`], so the evaluator itself never touches the file system;
//! [`FsLoader`] reads files relative to the `.mu` file's folder (the one place where `dsl`
//! reads a file, as the architecture allows).
//!
//! # CSV
//! One matrix row per line, entries separated by commas (spaces, tabs or semicolons are also
//! accepted), blank lines and lines starting with `#` skipped; every row must have the same
//! number of entries.
//!
//! # MATLAB v5 `.mat`
//! Format as documented by MathWorks, "MAT-File Format" (Level 5): a 128-byte header (text,
//! subsystem offset, version `0x0100`, endian indicator `IM`/`MI`), then data elements, each an
//! 8-byte tag (type, byte count) or a 4-byte "small element" tag with up to 4 bytes of data;
//! regular elements are padded to 8 bytes. A variable is an `miMATRIX` element holding array
//! flags (class), dimensions, name, and the real (then imaginary) part in any numeric storage
//! type, column-major. `miCOMPRESSED` elements (zlib streams holding one `miMATRIX`, written by
//! MATLAB ≥ 7 by default) are inflated (flate2) and decoded the same way.
//! Only 2-D real numeric arrays can be loaded (double, single and integer classes; sparse,
//! cell, struct and char arrays are rejected with their class named).

use std::path::PathBuf;

use faer::Mat;

/// Where `load()` gets bytes from.
pub trait Loader: Sync {
    /// The bytes of the file `path` as written in the `.mu` source.
    ///
    /// # Errors
    /// A message saying why the file cannot be read.
    fn read(&self, path: &str) -> Result<Vec<u8>, String>;
}

/// Reads files relative to a base folder (the `.mu` file's folder).
#[derive(Clone, Debug)]
pub struct FsLoader {
    /// The folder relative paths are resolved against.
    pub base: PathBuf,
}

impl Loader for FsLoader {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        let p = self.base.join(path);
        std::fs::read(&p).map_err(|e| format!("cannot read `{}`: {e}", p.display()))
    }
}

/// A loader that refuses every file (for sources without a folder).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoLoader;

impl Loader for NoLoader {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        Err(format!("cannot load `{path}`: no folder to load files from"))
    }
}

/// Parses CSV text into a real matrix.
///
/// # Errors
/// A message with the line (and entry) number for unparsable numbers and ragged rows.
pub fn parse_csv(text: &str) -> Result<Mat<f64>, String> {
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut first_line = 0;
    for (no, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let row: Vec<f64> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .enumerate()
            .map(|(k, s)| {
                s.parse::<f64>()
                    .map_err(|_| format!("line {}, entry {}: `{s}` is not a number", no + 1, k + 1))
            })
            .collect::<Result<_, _>>()?;
        if let Some(first) = rows.first()
            && first.len() != row.len()
        {
            return Err(format!(
                "line {} has {} entries but line {} has {}",
                no + 1,
                row.len(),
                first_line + 1,
                first.len()
            ));
        }
        if rows.is_empty() {
            first_line = no;
        }
        rows.push(row);
    }
    let ncols = rows.first().map_or(0, Vec::len);
    Ok(Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j]))
}

// Data types of MAT v5 elements.
const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT16: u32 = 3;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_INT64: u32 = 12;
const MI_UINT64: u32 = 13;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;

/// Array classes 6..=15 are numeric (double, single, int8 … uint64).
fn class_name(c: u32) -> &'static str {
    match c {
        1 => "cell",
        2 => "struct",
        3 => "object",
        4 => "char",
        5 => "sparse",
        6 => "double",
        7 => "single",
        8..=15 => "integer",
        _ => "unknown",
    }
}

/// A byte reader with the file's endianness.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    big: bool,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.pos.checked_add(n).filter(|e| *e <= self.bytes.len()).ok_or_else(|| {
            format!("truncated .mat file: needed {n} bytes at offset {}", self.pos)
        })?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        let a = [b[0], b[1], b[2], b[3]];
        Ok(if self.big { u32::from_be_bytes(a) } else { u32::from_le_bytes(a) })
    }

    /// One element: its type and data (small elements included); skips the padding.
    fn element(&mut self) -> Result<(u32, &'a [u8]), String> {
        let first = self.u32()?;
        if first >> 16 != 0 {
            // Small data element: 2 bytes count, 2 bytes type, 4 bytes data.
            let n = (first >> 16) as usize;
            let ty = first & 0xffff;
            let data = self.take(4)?;
            if n > 4 {
                return Err(format!("corrupt .mat file: small element of {n} bytes"));
            }
            return Ok((ty, &data[..n]));
        }
        let n = self.u32()? as usize;
        let data = self.take(n)?;
        // Regular elements are padded to 8 bytes; compressed ones are not (MATLAB and SciPy
        // write the next tag right after the zlib stream).
        let pad = if first == MI_COMPRESSED { 0 } else { (8 - n % 8) % 8 };
        if self.pos + pad <= self.bytes.len() {
            self.pos += pad;
        }
        Ok((first, data))
    }
}

/// Decodes numeric data of storage type `ty` into `f64`s.
fn numbers(ty: u32, data: &[u8], big: bool) -> Result<Vec<f64>, String> {
    macro_rules! conv {
        ($t:ty, $n:expr) => {
            data.chunks_exact($n)
                .map(|c| {
                    let mut a = [0u8; $n];
                    a.copy_from_slice(c);
                    (if big { <$t>::from_be_bytes(a) } else { <$t>::from_le_bytes(a) }) as f64
                })
                .collect()
        };
    }
    Ok(match ty {
        MI_INT8 => data.iter().map(|&b| f64::from(b as i8)).collect(),
        MI_UINT8 => data.iter().map(|&b| f64::from(b)).collect(),
        MI_INT16 => conv!(i16, 2),
        MI_UINT16 => conv!(u16, 2),
        MI_INT32 => conv!(i32, 4),
        MI_UINT32 => conv!(u32, 4),
        MI_SINGLE => conv!(f32, 4),
        MI_DOUBLE => conv!(f64, 8),
        MI_INT64 => conv!(i64, 8),
        MI_UINT64 => conv!(u64, 8),
        other => return Err(format!("unsupported numeric storage type {other} in .mat file")),
    })
}

/// Largest decompressed size of one `miCOMPRESSED` element (1 GiB): a guard against a
/// corrupt or hostile zlib stream ("zip bomb"), far above any matrix a design file loads.
const MAX_INFLATED_BYTES: u64 = 1 << 30;

/// Inflates one `miCOMPRESSED` element (a zlib stream holding one data element).
fn inflate(data: &[u8]) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let mut out = Vec::new();
    flate2::read::ZlibDecoder::new(data)
        .take(MAX_INFLATED_BYTES + 1)
        .read_to_end(&mut out)
        .map_err(|e| format!("corrupt .mat file: a compressed element does not inflate ({e})"))?;
    if out.len() as u64 > MAX_INFLATED_BYTES {
        return Err(format!(
            "a compressed element of the .mat file inflates to more than {MAX_INFLATED_BYTES} bytes"
        ));
    }
    Ok(out)
}

/// Decodes one `miMATRIX` element's data: `Ok(Ok(matrix))` when it is variable `var`,
/// `Ok(Err(name))` with its name when it is another variable.
fn matrix_element(data: &[u8], var: &str, big: bool) -> Result<Result<Mat<f64>, String>, String> {
    let mut m = Reader { bytes: data, pos: 0, big };
    let (_, flags) = m.element()?;
    if flags.len() < 8 {
        return Err("corrupt .mat file: short array flags".into());
    }
    let mut fr = Reader { bytes: flags, pos: 0, big };
    let f0 = fr.u32()?;
    let class = f0 & 0xff;
    let complex = f0 & 0x0800 != 0;
    let (_, dims) = m.element()?;
    let dims: Vec<i64> = numbers(MI_INT32, dims, big)?.into_iter().map(|x| x as i64).collect();
    let (_, name) = m.element()?;
    let name = String::from_utf8_lossy(name).into_owned();
    if name != var {
        return Ok(Err(name));
    }
    if !(6..=15).contains(&class) {
        return Err(format!("`{var}` is a {} array, not a numeric matrix", class_name(class)));
    }
    if complex {
        return Err(format!("`{var}` is complex; `load` reads real matrices"));
    }
    if dims.len() != 2 {
        return Err(format!("`{var}` has {} dimensions; `load` reads 2-D matrices", dims.len()));
    }
    let (rows, cols) = (dims[0].max(0) as usize, dims[1].max(0) as usize);
    let (ty, re) = m.element()?;
    let vals = numbers(ty, re, big)?;
    if Some(vals.len()) != rows.checked_mul(cols) {
        return Err(format!(
            "corrupt .mat file: `{var}` is {rows}×{cols} but holds {} values",
            vals.len()
        ));
    }
    // Column-major storage.
    Ok(Ok(Mat::from_fn(rows, cols, |i, j| vals[j * rows + i])))
}

/// Reads variable `var` of a MATLAB v5 `.mat` file as a real matrix.
///
/// Uncompressed (`-v6`) and compressed (MATLAB ≥ 7's default, `miCOMPRESSED`) variables are
/// both read; a compressed element is inflated and its inner `miMATRIX` decoded the same way.
///
/// # Errors
/// A message when the file is not a v5 MAT-file, is truncated or a compressed element is
/// corrupt, holds no variable `var` (the variables present are listed), or `var` is not a
/// 2-D real numeric array.
pub fn read_mat(bytes: &[u8], var: &str) -> Result<Mat<f64>, String> {
    if bytes.len() < 128 {
        return Err("not a MATLAB v5 .mat file (shorter than its 128-byte header)".into());
    }
    let big = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => {
            return Err(
                "not a MATLAB v5 .mat file (no endian indicator; v7.3 HDF5 files are not supported)"
                    .into(),
            );
        }
    };
    let mut r = Reader { bytes, pos: 128, big };
    let mut names = Vec::new();
    while r.pos + 8 <= bytes.len() {
        let (ty, data) = r.element()?;
        let found = match ty {
            MI_MATRIX => matrix_element(data, var, big)?,
            MI_COMPRESSED => {
                let inner = inflate(data)?;
                let mut ir = Reader { bytes: &inner, pos: 0, big };
                match ir.element()? {
                    (MI_MATRIX, d) => matrix_element(d, var, big)?,
                    _ => continue,
                }
            }
            _ => continue,
        };
        match found {
            Ok(m) => return Ok(m),
            Err(name) => names.push(name),
        }
    }
    Err(if names.is_empty() {
        format!("no variable `{var}` in the .mat file (it holds no matrices)")
    } else {
        format!("no variable `{var}` in the .mat file; it holds: {}", names.join(", "))
    })
}

/// Test helper: writes a minimal little-endian v5 MAT-file with real double matrices.
#[cfg(test)]
pub(crate) fn write_mat(vars: &[(&str, &Mat<f64>)]) -> Vec<u8> {
    fn elem(out: &mut Vec<u8>, ty: u32, data: &[u8]) {
        out.extend_from_slice(&ty.to_le_bytes());
        out.extend_from_slice(&(data.len() as u32).to_le_bytes());
        out.extend_from_slice(data);
        out.resize(out.len() + (8 - data.len() % 8) % 8, 0);
    }
    let mut out = vec![b' '; 116];
    out[..20].copy_from_slice(b"MATLAB 5.0 MAT-file,");
    out.extend_from_slice(&[0; 8]);
    out.extend_from_slice(&0x0100u16.to_le_bytes());
    out.extend_from_slice(b"IM");
    for (name, m) in vars {
        let mut body = Vec::new();
        let mut flags = 6u32.to_le_bytes().to_vec();
        flags.extend_from_slice(&[0; 4]);
        elem(&mut body, MI_UINT32, &flags);
        let mut dims = (m.nrows() as i32).to_le_bytes().to_vec();
        dims.extend_from_slice(&(m.ncols() as i32).to_le_bytes());
        elem(&mut body, MI_INT32, &dims);
        elem(&mut body, MI_INT8, name.as_bytes());
        let mut re = Vec::new();
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                re.extend_from_slice(&m[(i, j)].to_le_bytes());
            }
        }
        elem(&mut body, MI_DOUBLE, &re);
        elem(&mut out, MI_MATRIX, &body);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_rows_and_errors() {
        let m = parse_csv("# header\n1, 2, 3\n\n4,5,6\n").unwrap();
        assert_eq!((m.nrows(), m.ncols(), m[(1, 2)]), (2, 3, 6.0));
        assert_eq!(parse_csv("1,2\n3\n").unwrap_err(), "line 2 has 1 entries but line 1 has 2");
        assert!(parse_csv("1,x\n").unwrap_err().contains("`x` is not a number"));
    }

    #[test]
    fn mat_round_trip_and_messages() {
        let a = Mat::from_fn(2, 3, |i, j| (i * 3 + j) as f64 - 1.5);
        let b = Mat::from_fn(1, 1, |_, _| 7.0);
        let bytes = write_mat(&[("B", &b), ("A", &a)]);
        let got = read_mat(&bytes, "A").unwrap();
        testkit::approx::assert_mat_close(got.as_ref(), a.as_ref(), 0.0, 0.0);
        assert_eq!(read_mat(&bytes, "B").unwrap()[(0, 0)], 7.0);
        let e = read_mat(&bytes, "C").unwrap_err();
        assert_eq!(e, "no variable `C` in the .mat file; it holds: B, A");
        assert!(read_mat(&bytes[..100], "A").unwrap_err().contains("128-byte header"));
        assert!(read_mat(&bytes[..190], "A").unwrap_err().contains("truncated"));
    }

    /// Wraps each `miMATRIX` element after the header in an `miCOMPRESSED` zlib stream, as
    /// MATLAB ≥ 7 writes them.
    fn compress_elements(v5: &[u8]) -> Vec<u8> {
        use flate2::{Compression, write::ZlibEncoder};
        use std::io::Write;
        let mut out = v5[..128].to_vec();
        let mut pos = 128;
        while pos + 8 <= v5.len() {
            let n = u32::from_le_bytes([v5[pos + 4], v5[pos + 5], v5[pos + 6], v5[pos + 7]]);
            let end = pos + 8 + n as usize;
            let mut z = ZlibEncoder::new(Vec::new(), Compression::default());
            z.write_all(&v5[pos..end]).unwrap();
            let data = z.finish().unwrap();
            out.extend_from_slice(&MI_COMPRESSED.to_le_bytes());
            out.extend_from_slice(&(data.len() as u32).to_le_bytes());
            out.extend_from_slice(&data);
            pos = end + (8 - n as usize % 8) % 8;
        }
        out
    }

    #[test]
    fn compressed_mat_round_trip_and_messages() {
        let a = Mat::from_fn(3, 2, |i, j| (i as f64 - 0.25) * (j as f64 + 1.5));
        let b = Mat::from_fn(1, 4, |_, j| j as f64);
        let bytes = compress_elements(&write_mat(&[("B", &b), ("A", &a)]));
        assert!(bytes.len() > 136 && bytes[128..132] == MI_COMPRESSED.to_le_bytes());
        let got = read_mat(&bytes, "A").unwrap();
        testkit::approx::assert_mat_close(got.as_ref(), a.as_ref(), 0.0, 0.0);
        assert_eq!(read_mat(&bytes, "B").unwrap()[(0, 3)], 3.0);
        assert_eq!(
            read_mat(&bytes, "C").unwrap_err(),
            "no variable `C` in the .mat file; it holds: B, A"
        );
        // A damaged zlib stream is an error, never a panic or a wrong matrix.
        let mut bad = bytes.clone();
        for x in &mut bad[140..150] {
            *x ^= 0x5a;
        }
        let e = read_mat(&bad, "A").unwrap_err();
        assert!(e.contains("corrupt") || e.contains("truncated"), "{e}");
    }

    #[test]
    fn mat_small_elements_and_integer_storage() {
        // MATLAB stores small integers in doubles as miUINT8 and short names as small elements.
        let mut out = write_mat(&[]);
        let mut body = Vec::new();
        body.extend_from_slice(&MI_UINT32.to_le_bytes());
        body.extend_from_slice(&8u32.to_le_bytes());
        body.extend_from_slice(&6u32.to_le_bytes());
        body.extend_from_slice(&[0; 4]);
        body.extend_from_slice(&MI_INT32.to_le_bytes());
        body.extend_from_slice(&8u32.to_le_bytes());
        body.extend_from_slice(&2i32.to_le_bytes());
        body.extend_from_slice(&1i32.to_le_bytes());
        // Small element name "x": count 1, type miINT8.
        body.extend_from_slice(&((1u32 << 16) | MI_INT8).to_le_bytes());
        body.extend_from_slice(b"x\0\0\0");
        // Small element data: two uint8 values.
        body.extend_from_slice(&((2u32 << 16) | MI_UINT8).to_le_bytes());
        body.extend_from_slice(&[3, 250, 0, 0]);
        out.extend_from_slice(&MI_MATRIX.to_le_bytes());
        out.extend_from_slice(&(body.len() as u32).to_le_bytes());
        out.extend_from_slice(&body);
        let m = read_mat(&out, "x").unwrap();
        assert_eq!((m.nrows(), m.ncols(), m[(0, 0)], m[(1, 0)]), (2, 1, 3.0, 250.0));
    }
}
