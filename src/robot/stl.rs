//! STL mesh reading (binary and ASCII): the vertices are all a bounding capsule needs.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::geometry::Vec3;

/// Why a mesh file could not be read.
#[derive(Debug, Error)]
pub enum StlError {
    /// The file could not be opened or read.
    #[error("mesh {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The contents are not an STL mesh.
    #[error("mesh {path}: not a binary or ASCII STL file: {reason}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// Every vertex (three per facet, repeats included) of the STL file at `path`, in its units.
pub fn read_stl_vertices(path: &Path) -> Result<Vec<Vec3>, StlError> {
    let bytes = std::fs::read(path).map_err(|source| StlError::Io {
        path: path.into(),
        source,
    })?;
    parse_stl(&bytes).map_err(|reason| StlError::Format {
        path: path.into(),
        reason,
    })
}

/// The vertices of an STL file's contents; binary when the facet count in the header matches
/// the length (an ASCII file may not begin with "solid" otherwise, but a binary one may).
pub fn parse_stl(bytes: &[u8]) -> Result<Vec<Vec3>, String> {
    let vertices = if let Some(count) = binary_facet_count(bytes) {
        parse_binary(bytes, count)
    } else if bytes.starts_with(b"solid") {
        let text =
            std::str::from_utf8(bytes).map_err(|e| format!("ASCII STL is not UTF-8: {e}"))?;
        parse_ascii(text)?
    } else {
        return Err(format!(
            "{} bytes, neither 84 + 50 n bytes (binary) nor starting with 'solid' (ASCII)",
            bytes.len()
        ));
    };
    if vertices.is_empty() {
        return Err("no facets".into());
    }
    if let Some(bad) = vertices.iter().find(|v| !v.iter().all(|c| c.is_finite())) {
        return Err(format!("vertex {bad:?} is not finite"));
    }
    Ok(vertices)
}

/// Facet count of a binary STL whose length matches it, else `None`.
fn binary_facet_count(bytes: &[u8]) -> Option<usize> {
    let header: [u8; 4] = bytes.get(80..84)?.try_into().ok()?;
    let count = u32::from_le_bytes(header) as usize;
    (bytes.len() == 84 + 50 * count).then_some(count)
}

/// Vertices of a binary STL of `count` facets: 12 f32 per 50-byte record, normal first.
fn parse_binary(bytes: &[u8], count: usize) -> Vec<Vec3> {
    let float = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as f64;
    let mut vertices = Vec::with_capacity(3 * count);
    for facet in 0..count {
        let record = 84 + 50 * facet;
        for corner in 0..3 {
            let at = record + 12 + 12 * corner;
            vertices.push(Vec3::new(float(at), float(at + 4), float(at + 8)));
        }
    }
    vertices
}

/// Vertices of an ASCII STL: every `vertex x y z` line.
fn parse_ascii(text: &str) -> Result<Vec<Vec3>, String> {
    let mut vertices = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        let mut coordinate = || -> Result<f64, String> {
            let word = words
                .next()
                .ok_or_else(|| format!("line {}: a vertex needs 3 coordinates", number + 1))?;
            word.parse::<f64>()
                .map_err(|e| format!("line {}: '{word}': {e}", number + 1))
        };
        vertices.push(Vec3::new(coordinate()?, coordinate()?, coordinate()?));
    }
    Ok(vertices)
}
