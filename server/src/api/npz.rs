//! NumPy `.npz` archives (a zip of `.npy` arrays, stored uncompressed) for Python users.

use std::io::{Cursor, Write};

/// One little-endian array: name, shape and values.
pub enum Array<'a> {
    F64(&'a str, Vec<usize>, &'a [f64]),
    I64(&'a str, Vec<usize>, &'a [i64]),
}

/// An `.npy` v1.0 file: magic, header dictionary padded to 64 bytes, raw data.
fn npy(descr: &str, shape: &[usize], data: &[u8]) -> Vec<u8> {
    let dims = match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {dims}, }}");
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

/// Writes the arrays into one archive.
pub fn write(arrays: &[Array<'_>]) -> Result<Vec<u8>, String> {
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .large_file(true);
    for a in arrays {
        let (name, bytes) = match a {
            Array::F64(name, shape, v) => {
                let data: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
                (name, npy("<f8", shape, &data))
            }
            Array::I64(name, shape, v) => {
                let data: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
                (name, npy("<i8", shape, &data))
            }
        };
        zip.start_file(format!("{name}.npy"), options)
            .map_err(|e| e.to_string())?;
        zip.write_all(&bytes).map_err(|e| e.to_string())?;
    }
    Ok(zip.finish().map_err(|e| e.to_string())?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_is_aligned_and_data_follows() {
        let v = [1.0f64, 2.0, 3.0, 4.0, 5.0, 6.0];
        let data: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        let file = npy("<f8", &[2, 3], &data);
        let header_len = u16::from_le_bytes([file[8], file[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        let header = std::str::from_utf8(&file[10..10 + header_len]).unwrap();
        assert!(header.contains("'shape': (2, 3)"), "{header}");
        assert!(header.ends_with('\n'));
        assert_eq!(&file[10 + header_len..], &data[..]);
        let one = npy("<i8", &[4], &[0; 32]);
        let h = u16::from_le_bytes([one[8], one[9]]) as usize;
        assert!(std::str::from_utf8(&one[10..10 + h])
            .unwrap()
            .contains("(4,)"));
        let archive = write(&[Array::F64("a", vec![2, 3], &v)]).unwrap();
        assert_eq!(&archive[..2], b"PK");
    }
}
