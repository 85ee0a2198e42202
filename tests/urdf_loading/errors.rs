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
