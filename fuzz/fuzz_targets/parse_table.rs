//! The table parser on arbitrary text, and the whole compiler (derive, analyse, emit) on every
//! table that parses: no input may panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(table) = dh_codegen::parse::parse_text(text) {
        // Bound the work: the fuzzer finds long chains quickly, and each joint costs time.
        if table.dof() <= 8 {
            let tokens = dh_codegen::compile(&table).tokens();
            assert!(!tokens.is_empty());
        }
    }
});
