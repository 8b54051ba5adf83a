//! The creep-force table is cached on disk (`src/creep/table.rs`): its key must change whenever
//! the code that computes it changes, not only with the program's version. This build script
//! hashes the source of that code — the rolling-contact solver, Hertz's formulas, the table and
//! the patch types it uses — into `RAILCORR_TABLE_CODE_HASH` (64-bit FNV-1a of the files' bytes
//! in a fixed order), which the table's identity and file name carry. Test files are left out:
//! a new test does not change a table.

use std::path::Path;

fn main() {
    let src = Path::new("src");
    let mut files: Vec<_> = std::fs::read_dir(src.join("rolling_contact"))
        .expect("src/rolling_contact")
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs") && !p.ends_with("tests.rs"))
        .collect();
    files.push(src.join("creep").join("table.rs"));
    files.push(src.join("creep").join("patch.rs"));
    files.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for f in &files {
        println!("cargo:rerun-if-changed={}", f.display());
        let name = f.to_string_lossy().replace('\\', "/");
        for b in name.bytes().chain(std::fs::read(f).expect("source file")) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    println!("cargo:rerun-if-changed=src/rolling_contact");
    println!("cargo:rustc-env=RAILCORR_TABLE_CODE_HASH={h:016x}");
}
