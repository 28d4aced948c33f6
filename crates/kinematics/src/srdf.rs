//! The `<disable_collisions>` elements of an SRDF file.

use quick_xml::Reader;
use quick_xml::events::Event;

use crate::KinematicsError;

/// The link pairs an SRDF file disables, in file order.
pub(crate) fn disabled_pairs(text: &str) -> Result<Vec<(String, String)>, KinematicsError> {
    let refuse = |reader: &Reader<&[u8]>, message: String| KinematicsError::SrdfParse {
        message: format!("{message} (at byte {})", reader.buffer_position()),
    };
    let mut reader = Reader::from_str(text);
    let mut pairs = Vec::new();
    loop {
        let event = reader
            .read_event()
            .map_err(|e| refuse(&reader, e.to_string()))?;
        match event {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) if e.name().as_ref() == b"disable_collisions" => {
                let (mut a, mut b) = (None, None);
                for attribute in e.attributes() {
                    let attribute = attribute.map_err(|e| refuse(&reader, e.to_string()))?;
                    let value = attribute
                        .unescape_value()
                        .map_err(|e| refuse(&reader, e.to_string()))?
                        .into_owned();
                    match attribute.key.as_ref() {
                        b"link1" => a = Some(value),
                        b"link2" => b = Some(value),
                        _ => {}
                    }
                }
                match (a, b) {
                    (Some(a), Some(b)) => pairs.push((a, b)),
                    _ => {
                        return Err(refuse(
                            &reader,
                            "<disable_collisions> needs both link1 and link2".to_owned(),
                        ));
                    }
                }
            }
            _ => {}
        }
    }
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_disabled_pairs() {
        let text = r#"<?xml version="1.0"?>
<robot name="r">
  <disable_collisions link1="a" link2="b" reason="Adjacent"/>
  <group name="arm"><chain base_link="a" tip_link="c"/></group>
  <disable_collisions link1="a" link2="c" reason="Never"></disable_collisions>
</robot>"#;
        let pairs = disabled_pairs(text).unwrap();
        assert_eq!(pairs, [("a".into(), "b".into()), ("a".into(), "c".into())]);
        assert!(disabled_pairs(r#"<robot><disable_collisions link1="a"/></robot>"#).is_err());
        assert!(disabled_pairs("<robot><disable_collisions link1='a' link2='b'></robot>").is_err());
    }
}
