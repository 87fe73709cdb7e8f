//! A reader for MATLAB level-5 MAT-files (`.mat`, v5 to v7: what `save` writes
//! unless told `-v7.3`), numeric matrices only: what vibration data sets ship,
//! e.g. the Case Western Reserve University bearing data (`X105_DE_time`, an
//! N x 1 double, beside `X105RPM`, a scalar).
//!
//! The format (MathWorks, "MAT-File Format", level 5): a 128-byte header (text,
//! subsystem offset, version 0x0100, the endian indicator `IM` for little-endian
//! files or `MI`), then data elements, each an 8-byte tag (type, byte count) and its
//! data padded to 8 bytes, or a small element (count and type packed in the first 4
//! bytes, at most 4 data bytes in the next 4). A variable is a `miMATRIX` element
//! (array flags with its class, dimensions, name, real part, imaginary part if
//! complex), possibly zlib-compressed inside a `miCOMPRESSED` element (v7). Cells,
//! structs, sparse and character arrays, objects and the imaginary parts are
//! skipped: a signal is a real numeric vector.
//!
//! Written here rather than taken from crates.io: the crates there (`matfile`
//! 0.5, unmaintained since 2021 and pulling `nom` 5; `matrw`, young) bring more than
//! these hundred lines of one format, whose reader needs only `flate2`.

use std::io::Read;

/// A numeric variable of a MAT-file: its name, dimensions and real values
/// (column-major, converted to f64).
#[derive(Debug, Clone, PartialEq)]
pub struct MatVar {
    /// The variable's name.
    pub name: String,
    /// Its dimensions (rows, columns, ...).
    pub dims: Vec<usize>,
    /// Its values, column-major.
    pub values: Vec<f64>,
}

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

/// The numeric classes (`mxDOUBLE_CLASS` = 6 to `mxUINT64_CLASS` = 15).
const NUMERIC_CLASSES: std::ops::RangeInclusive<u8> = 6..=15;

struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
    big: bool,
}

impl<'a> Cursor<'a> {
    fn u32(&mut self) -> Result<u32, String> {
        let b = self
            .data
            .get(self.pos..self.pos + 4)
            .ok_or("truncated element tag")?;
        self.pos += 4;
        let a = [b[0], b[1], b[2], b[3]];
        Ok(if self.big {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        })
    }

    /// The next element: its type and data.
    fn element(&mut self) -> Result<(u32, &'a [u8]), String> {
        let first = self.u32()?;
        if first >> 16 != 0 {
            // Small element: count in the upper half, type in the lower, 4 data bytes.
            let (n, ty) = ((first >> 16) as usize, first & 0xffff);
            if n > 4 {
                return Err(format!("small element of {n} bytes (at most 4)"));
            }
            let d = self
                .data
                .get(self.pos..self.pos + 4)
                .ok_or("truncated small element")?;
            self.pos += 4;
            return Ok((ty, &d[..n]));
        }
        let n = self.u32()? as usize;
        let d = self
            .data
            .get(self.pos..self.pos.checked_add(n).ok_or("element too large")?)
            .ok_or_else(|| format!("element of {n} bytes runs past the end of the file"))?;
        // Compressed elements are not padded; all others to 8 bytes.
        self.pos += if first == MI_COMPRESSED {
            n
        } else {
            n.div_ceil(8) * 8
        };
        Ok((first, d))
    }

    fn done(&self) -> bool {
        self.pos >= self.data.len()
    }
}

/// `data` of element type `ty` as f64s (64-bit integers beyond 2^53 rounded).
#[allow(clippy::cast_lossless, clippy::cast_precision_loss)]
fn numbers(ty: u32, data: &[u8], big: bool) -> Result<Vec<f64>, String> {
    macro_rules! conv {
        ($t:ty, $n:expr) => {
            data.chunks_exact($n)
                .map(|c| {
                    let a: [u8; $n] = c.try_into().expect("chunk size");
                    (if big {
                        <$t>::from_be_bytes(a)
                    } else {
                        <$t>::from_le_bytes(a)
                    }) as f64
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
        other => return Err(format!("data type {other} is not numeric")),
    })
}

/// A `miMATRIX` element's contents, if it is a real-valued numeric array.
fn matrix(data: &[u8], big: bool) -> Result<Option<MatVar>, String> {
    if data.is_empty() {
        return Ok(None);
    }
    let mut c = Cursor { data, pos: 0, big };
    let (_, flags) = c.element()?;
    let flag_word = Cursor {
        data: flags,
        pos: 0,
        big,
    }
    .u32()?;
    let class = (flag_word & 0xff) as u8;
    if !NUMERIC_CLASSES.contains(&class) {
        return Ok(None);
    }
    let (_, dims) = c.element()?;
    let dims: Vec<usize> = numbers(MI_INT32, dims, big)?
        .into_iter()
        .map(|d| d as usize)
        .collect();
    let (_, name) = c.element()?;
    let name = String::from_utf8_lossy(name).into_owned();
    let (ty, real) = c.element()?;
    let values = numbers(ty, real, big)?;
    let count: usize = dims.iter().product();
    if values.len() != count {
        return Err(format!(
            "variable `{name}`: {} values for dimensions {dims:?}",
            values.len()
        ));
    }
    Ok(Some(MatVar { name, dims, values }))
}

/// Every real numeric variable of the MAT-file `bytes`, in file order; at most
/// `max_bytes` of decompressed data per compressed variable.
/// # Errors
///
/// Bytes that are not a level-5 MAT-file, a variable that cannot be read, or
/// one beyond `max_bytes` decompressed, as a message.
///
pub fn read_mat(bytes: &[u8], max_bytes: u64) -> Result<Vec<MatVar>, String> {
    if bytes.len() < 128 {
        return Err("not a MAT-file: shorter than its 128-byte header".into());
    }
    if bytes.starts_with(b"MATLAB 7.3") || bytes.starts_with(b"\x89HDF") {
        return Err("a MATLAB v7.3 file (HDF5): save it with -v7 or -v6".into());
    }
    if !bytes.starts_with(b"MATLAB 5.0 MAT-file") {
        return Err(
            "not a MATLAB level-5 MAT-file (its header text does not start with \
                    `MATLAB 5.0 MAT-file`)"
                .into(),
        );
    }
    let big = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => return Err("MAT-file header: no endian indicator (IM or MI)".into()),
    };
    let mut c = Cursor {
        data: &bytes[128..],
        pos: 0,
        big,
    };
    let mut vars = vec![];
    while !c.done() {
        let (ty, data) = c.element()?;
        match ty {
            MI_MATRIX => vars.extend(matrix(data, big)?),
            MI_COMPRESSED => {
                let mut inner = vec![];
                flate2::read::ZlibDecoder::new(data)
                    .take(max_bytes.saturating_add(1))
                    .read_to_end(&mut inner)
                    .map_err(|e| format!("compressed variable: {e}"))?;
                if inner.len() as u64 > max_bytes {
                    return Err(format!(
                        "a compressed variable holds more than {max_bytes} bytes"
                    ));
                }
                let mut ic = Cursor {
                    data: &inner,
                    pos: 0,
                    big,
                };
                let (ity, idata) = ic.element()?;
                if ity == MI_MATRIX {
                    vars.extend(matrix(idata, big)?);
                }
            }
            _ => {}
        }
    }
    Ok(vars)
}

/// A MAT-file of `vars` (little-endian, uncompressed doubles; with `compress`,
/// each variable zlib-compressed as v7 does): for tests and examples.
pub fn write_mat(vars: &[MatVar], compress: bool) -> Vec<u8> {
    let mut out = vec![b' '; 116];
    let text = b"MATLAB 5.0 MAT-file, written by bearing-dynamics";
    out[..text.len()].copy_from_slice(text);
    out.extend_from_slice(&[0; 8]);
    out.extend_from_slice(&0x0100u16.to_le_bytes());
    out.extend_from_slice(b"IM");
    let element = |ty: u32, data: &[u8]| -> Vec<u8> {
        let mut e = ty.to_le_bytes().to_vec();
        e.extend_from_slice(&(data.len() as u32).to_le_bytes());
        e.extend_from_slice(data);
        e.resize(e.len().div_ceil(8) * 8, 0);
        e
    };
    for v in vars {
        let mut m = element(
            MI_UINT32,
            &[6u32.to_le_bytes(), 0u32.to_le_bytes()].concat(),
        );
        let dims: Vec<u8> = v
            .dims
            .iter()
            .flat_map(|&d| (d as i32).to_le_bytes())
            .collect();
        m.extend(element(MI_INT32, &dims));
        m.extend(element(MI_INT8, v.name.as_bytes()));
        let vals: Vec<u8> = v.values.iter().flat_map(|x| x.to_le_bytes()).collect();
        m.extend(element(MI_DOUBLE, &vals));
        let matrix = element(MI_MATRIX, &m);
        if compress {
            let mut z = flate2::write::ZlibEncoder::new(vec![], flate2::Compression::default());
            std::io::Write::write_all(&mut z, &matrix).expect("in memory");
            let z = z.finish().expect("in memory");
            out.extend_from_slice(&MI_COMPRESSED.to_le_bytes());
            out.extend_from_slice(&(z.len() as u32).to_le_bytes());
            out.extend_from_slice(&z);
        } else {
            out.extend(matrix);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cwru_like() -> Vec<MatVar> {
        vec![
            MatVar {
                name: "X105_DE_time".into(),
                dims: vec![5, 1],
                values: vec![0.1, -0.2, 0.3, 1e-9, -4.5],
            },
            MatVar {
                name: "X105RPM".into(),
                dims: vec![1, 1],
                values: vec![1797.0],
            },
        ]
    }

    #[test]
    fn a_written_file_reads_back_bit_for_bit_compressed_or_not() {
        for compress in [false, true] {
            let bytes = write_mat(&cwru_like(), compress);
            assert_eq!(
                read_mat(&bytes, 1 << 20).unwrap(),
                cwru_like(),
                "{compress}"
            );
        }
    }

    #[test]
    fn a_big_endian_file_with_small_elements_and_other_classes_reads() {
        // Hand-made, big-endian (MI): an int16 2x1 matrix `a` whose name and dims
        // are small elements, then a char array (class 4), which is skipped.
        let mut f = vec![b' '; 116];
        f[..19].copy_from_slice(b"MATLAB 5.0 MAT-file");
        f.extend_from_slice(&[0; 8]);
        f.extend_from_slice(&[0x01, 0x00]);
        f.extend_from_slice(b"MI");
        let be = |x: u32| x.to_be_bytes();
        let mut m = vec![];
        m.extend(be(MI_UINT32));
        m.extend(be(8));
        m.extend(be(10)); // mxINT16_CLASS
        m.extend(be(0));
        m.extend(be(MI_INT32));
        m.extend(be(8));
        m.extend(be(2));
        m.extend(be(1));
        m.extend(be((1 << 16) | MI_INT8)); // small element: name "a"
        m.extend([b'a', 0, 0, 0]);
        m.extend(be((4 << 16) | MI_INT16)); // small element: two int16
        m.extend([0xff, 0xfe, 0x00, 0x07]); // -2, 7
        f.extend(be(MI_MATRIX));
        f.extend(be(m.len() as u32));
        f.extend(&m);
        let mut ch = vec![];
        ch.extend(be(MI_UINT32));
        ch.extend(be(8));
        ch.extend(be(4)); // mxCHAR_CLASS
        ch.extend(be(0));
        f.extend(be(MI_MATRIX));
        f.extend(be(ch.len() as u32));
        f.extend(&ch);
        let vars = read_mat(&f, 1 << 20).unwrap();
        assert_eq!(
            vars,
            [MatVar {
                name: "a".into(),
                dims: vec![2, 1],
                values: vec![-2.0, 7.0]
            }]
        );
    }

    #[test]
    fn what_is_not_a_level_5_file_is_refused() {
        assert!(read_mat(b"t,x\n0,1\n", 100)
            .unwrap_err()
            .contains("128-byte"));
        let mut v73 = b"MATLAB 7.3 MAT-file".to_vec();
        v73.resize(200, 0);
        assert!(read_mat(&v73, 100).unwrap_err().contains("v7.3"));
        let mut text = vec![b'x'; 200];
        text[..5].copy_from_slice(b"hello");
        assert!(read_mat(&text, 100).unwrap_err().contains("level-5"));
        // Truncated: the last variable cut short.
        let bytes = write_mat(&cwru_like(), false);
        assert!(read_mat(&bytes[..bytes.len() - 12], 1 << 20).is_err());
        // The decompression cap.
        let bytes = write_mat(&cwru_like(), true);
        assert!(read_mat(&bytes, 16)
            .unwrap_err()
            .contains("more than 16 bytes"));
    }
}
