//! Generates the parsers of `grammar/*.lalrpop` into `OUT_DIR`.

fn main() {
    // Without this line cargo would not notice grammar files added after the first build.
    println!("cargo:rerun-if-changed=grammar");
    if let Err(e) = lalrpop::Configuration::new()
        .set_in_dir("grammar")
        .emit_rerun_directives(true)
        .process()
    {
        eprintln!("lalrpop failed: {e}");
        std::process::exit(1);
    }
}
