//! Step 0b: the part of the URDF text the dynamics model is built from.
//!
//! The model needs `<link>` names and `<inertial>`, and `<joint>` with its origin, axis, limits, dynamics
//! and mimic. `<visual>` and `<collision>` geometry and the `<material>` definitions are for viewers and
//! collision checkers; `urdf-rs` nevertheless deserializes them and refuses a file over a visual-only
//! detail (iCub's `<texture />` without `filename`: "missing field `filename`", naming neither element nor
//! line). So, after [`super::syntax::check`] has accepted the whole text as well-formed XML, those elements
//! are cut out before `urdf-rs` reads it: a malformed visual cannot refuse an arm, and nothing the model
//! uses is dropped.

use quick_xml::events::Event;
use quick_xml::Reader;
use std::borrow::Cow;

/// Elements that carry no dynamics, cut out with everything inside them.
const NOT_DYNAMICS: &[&[u8]] = &[b"visual", b"collision", b"material"];

/// `text` without its [`NOT_DYNAMICS`] elements (borrowed when it has none). `text` must have passed
/// `syntax::check`; should the XML reader still stop, the text is returned whole and `urdf-rs` reports.
pub(crate) fn dynamics_only(text: &str) -> Cow<'_, str> {
    let mut reader = Reader::from_str(text);
    let mut cuts: Vec<(usize, usize)> = Vec::new();
    // (byte offset where the skipped element starts, its nesting depth)
    let mut open: Option<(usize, usize)> = None;
    let mut depth = 0usize;
    loop {
        let before = reader.buffer_position() as usize;
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(_) => return Cow::Borrowed(text),
        };
        let after = reader.buffer_position() as usize;
        match event {
            Event::Start(e) => {
                depth += 1;
                if open.is_none() && NOT_DYNAMICS.contains(&e.local_name().as_ref()) {
                    open = Some((before, depth));
                }
            }
            Event::End(_) => {
                if let Some((start, d)) = open {
                    if d == depth {
                        cuts.push((start, after));
                        open = None;
                    }
                }
                depth = depth.saturating_sub(1);
            }
            Event::Empty(e) if open.is_none() && NOT_DYNAMICS.contains(&e.local_name().as_ref()) => {
                cuts.push((before, after));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if cuts.is_empty() {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for (start, end) in cuts {
        out.push_str(&text[at..start]);
        at = end;
    }
    out.push_str(&text[at..]);
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visuals_collisions_and_materials_are_cut_and_the_rest_is_kept_verbatim() {
        let text = r#"<robot name="r">
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="a">
    <visual><geometry><mesh/></geometry><material name="x"><texture /></material></visual>
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision/>
  </link>
</robot>"#;
        let out = dynamics_only(text);
        assert!(!out.contains("visual") && !out.contains("collision") && !out.contains("material"), "{out}");
        assert!(out.contains(
            r#"<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#
        ));
        assert!(out.starts_with("<robot name=\"r\">") && out.ends_with("</robot>"));
    }

    #[test]
    fn a_file_without_such_elements_is_borrowed() {
        let text = r#"<robot name="r"><link name="a"/></robot>"#;
        assert!(matches!(dynamics_only(text), Cow::Borrowed(_)));
    }
}
