//! The reference table of docs/contact.md (issue 19): every row printed by
//! `cargo test -q --test contact contact_table -- --ignored --nocapture | grep '^|'`,
//! each row's claims asserted by the check that prints it.

#[test]
#[ignore]
fn contact_table() {
    println!("| case | load | n | reference | found | off by |");
    println!("|---|---|---:|---|---|---|");
    super::stick::rows();
    super::post::rows();
    super::tunnel::rows();
    super::rollers::rows();
}
