//! Bad inputs: each fails with an error naming the file, the element (with its line and
//! column) and the attribute.

use super::*;

/// The message of the error loading `text`, checked to name the file and each fragment.
fn rejection(text: &str, fragments: &[&str]) -> String {
    let message = match load_text(text) {
        Ok(_) => panic!("loaded, but should fail with {fragments:?}"),
        Err(e) => e.to_string(),
    };
    for f in std::iter::once(&"bad.urdf").chain(fragments) {
        assert!(message.contains(f), "`{message}` does not mention `{f}`");
    }
    message
}

#[test]
fn a_negative_modulus_is_rejected_naming_element_attribute_and_value() {
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="-5" shear_modulus="80e9" weight="false"/>"#;
    let message = rejection(
        &arm_urdf(flexible, "fixed", CYLINDER),
        &[
            "<rodchain:flexible link=\"rod\">",
            "attribute `youngs_modulus`",
            "expected a positive number, got `-5`",
        ],
    );
    // the element is on line 11 of the text (counted from the `<?xml` line)
    assert!(message.starts_with("bad.urdf:11:"), "{message}");
}

#[test]
fn an_unknown_tip_link_is_rejected() {
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false">
    <rodchain:tip type="guide" link="nowhere"/>
  </rodchain:flexible>"#;
    rejection(
        &arm_urdf(flexible, "fixed", CYLINDER),
        &[
            "<rodchain:tip link=\"nowhere\">",
            "attribute `link`",
            "no <link name=\"nowhere\">",
        ],
    );
}

#[test]
fn a_flexible_link_without_cylinder_or_radius_is_rejected() {
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" length="0.15" weight="false"/>"#;
    rejection(
        &arm_urdf(flexible, "fixed", ""),
        &[
            "<rodchain:flexible link=\"rod\">",
            "no <cylinder>",
            "<rodchain:section radius=",
        ],
    );
    let no_length = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false"/>"#;
    rejection(
        &arm_urdf(no_length, "fixed", ""),
        &["attribute `length`", "no <cylinder>"],
    );
}

#[test]
fn an_undeclared_namespace_prefix_is_an_xml_error_with_its_position() {
    let text = arm_urdf(
        r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false"/>"#,
        "fixed",
        CYLINDER,
    )
    .replace(r#" xmlns:rodchain="https://rodchain.dev/urdf/1""#, "");
    match load_text(&text) {
        Err(UrdfError::Xml {
            file,
            line,
            column,
            message,
        }) => {
            assert_eq!(file, "bad.urdf");
            // the first rodchain element is the motor, on line 10
            assert_eq!((line, column), (10, 4), "{message}");
            assert!(message.contains("rodchain"), "{message}");
        }
        Err(other) => panic!("expected an XML error, got: {other}"),
        Ok(_) => panic!("an undeclared prefix loaded"),
    }
}

#[test]
fn a_flexible_link_whose_parent_joint_is_not_fixed_is_rejected() {
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false"/>"#;
    rejection(
        &arm_urdf(flexible, "revolute", CYLINDER),
        &[
            "<rodchain:flexible link=\"rod\">",
            "<joint name=\"clamp\"> at line 7",
            "is `revolute`",
            "must be `fixed`",
        ],
    );
}

#[test]
fn a_misspelt_attribute_and_a_motor_on_a_fixed_joint_are_rejected() {
    let typo = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" wieght="false"/>"#;
    rejection(
        &arm_urdf(typo, "fixed", CYLINDER),
        &["attribute `wieght`", "unknown attribute"],
    );
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false"/>
  <rodchain:motor joint="end" stiffness="1"/>"#;
    rejection(
        &arm_urdf(flexible, "fixed", CYLINDER),
        &["<rodchain:motor joint=\"end\">", "joins a flexible"],
    );
}

/// The arm's rod has a child (`payload`): a free tip would leave it hanging from nothing.
#[test]
fn a_free_tip_on_a_flexible_link_with_a_child_is_rejected() {
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false">
    <rodchain:tip type="free" force="0 0 -1"/>
  </rodchain:flexible>"#;
    rejection(
        &arm_urdf(flexible, "fixed", CYLINDER),
        &[
            "<rodchain:tip",
            "attribute `type`",
            "has a child, `payload`",
            "hang from nothing",
        ],
    );
}

/// An inextensible model cannot hold a clamped tip between two bodies.
#[test]
fn an_inextensible_model_holding_a_clamped_tip_is_rejected_at_load() {
    for model in ["thin", "planar"] {
        let flexible = format!(
            r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false" model="{model}"/>"#
        );
        rejection(
            &arm_urdf(&flexible, "fixed", CYLINDER),
            &[
                "<rodchain:flexible link=\"rod\">",
                "attribute `model`",
                &format!("the `{model}` model cannot stretch"),
                "thin-extensible",
            ],
        );
    }
}

/// The rod is 0.15 m long; a clamp 0.3 m from its base is out of reach (checked at load,
/// not found at the first step).
#[test]
fn a_tip_frame_beyond_the_rods_reach_is_rejected_at_load() {
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false">
    <rodchain:tip type="clamp" link="payload" xyz="0 0 0.15"/>
  </rodchain:flexible>"#;
    let message = rejection(
        &arm_urdf(flexible, "fixed", CYLINDER),
        &["<rodchain:tip", "attribute `xyz`", "cannot reach it"],
    );
    // the payload sits at the rod's straight end, its z turned by 0.1 rad about x from the
    // rod's: 0.15 further along it, the tip frame is |(0, −0.15 sin 0.1, 0.15 + 0.15 cos 0.1)|
    // = 0.299625 m from the base, against a reach of 0.15 · 1.01 = 0.1515 m
    assert!(
        message.contains("0.299625 m") && message.contains("0.151500 m"),
        "{message}"
    );
}
