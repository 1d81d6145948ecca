fn main() {
    std::process::exit(sphi_cli::run(std::env::args_os()));
}
