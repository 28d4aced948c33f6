//! The guard in front of the XML parser: a URDF's size and nesting depth.

use crate::KinematicsError;

/// The largest URDF text read (16 MiB): robot descriptions are far smaller.
pub const MAX_URDF_BYTES: usize = 16 << 20;

/// The deepest element nesting a URDF may have: a robot's descriptions nest
/// a few levels; deep nesting only overflows the XML parser's stack.
pub const MAX_URDF_DEPTH: usize = 64;

/// Refuses text larger than [`MAX_URDF_BYTES`] or nested deeper than
/// [`MAX_URDF_DEPTH`], before the XML parser sees it.
pub(crate) fn check_xml_shape(text: &str, source_name: &str) -> Result<(), KinematicsError> {
    let refuse = |message: String| KinematicsError::UrdfParse {
        source_name: source_name.to_owned(),
        message,
    };
    if text.len() > MAX_URDF_BYTES {
        return Err(refuse(format!(
            "{} bytes, more than the {MAX_URDF_BYTES} a URDF may have",
            text.len()
        )));
    }
    // Element depth: `<name` opens, `</` and `/>` close; comments,
    // declarations and processing instructions are skipped whole.
    let bytes = text.as_bytes();
    let skip_past = |from: usize, end: &[u8]| {
        bytes[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(bytes.len(), |p| from + p + end.len())
    };
    let (mut depth, mut i) = (0usize, 0usize);
    while i < bytes.len() {
        if bytes[i] == b'<' {
            if bytes[i..].starts_with(b"<!--") {
                i = skip_past(i + 4, b"-->");
                continue;
            }
            match bytes.get(i + 1) {
                Some(b'?') => {
                    i = skip_past(i + 2, b"?>");
                    continue;
                }
                Some(b'!') => {
                    i = skip_past(i + 2, b">");
                    continue;
                }
                Some(b'/') => depth = depth.saturating_sub(1),
                Some(_) => {
                    depth += 1;
                    if depth > MAX_URDF_DEPTH {
                        return Err(refuse(format!(
                            "elements nested more than {MAX_URDF_DEPTH} deep"
                        )));
                    }
                }
                None => {}
            }
        } else if bytes[i] == b'/' && bytes.get(i + 1) == Some(&b'>') {
            depth = depth.saturating_sub(1);
        }
        i += 1;
    }
    Ok(())
}
