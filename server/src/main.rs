use clap::Parser;

fn main() {
    let args = dammp_server::cli::Cli::parse();
    std::process::exit(dammp_server::cli::run(args));
}
