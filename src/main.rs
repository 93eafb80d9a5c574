fn main() {
    std::process::exit(slitflow::cli::main());
}
