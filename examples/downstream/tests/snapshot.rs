//! The generated module snapshot-tested with insta, as docs/generated-code.md tells a user
//! to do: a change of the description or of the generator shows up as a reviewed diff of
//! the module's text (`cargo insta review`), not as a silent change of behaviour.

#[test]
fn generated_module_is_the_reviewed_one() {
    insta::assert_snapshot!(
        "tricopy_yaml",
        include_str!(concat!(env!("OUT_DIR"), "/tricopy_yaml.rs"))
    );
}
