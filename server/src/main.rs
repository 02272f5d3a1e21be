use clap::Parser;

/// mimalloc: candle's many short-lived tensor buffers make the system allocator a
/// measurable share of training time.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    let args = dammp_server::cli::Cli::parse();
    std::process::exit(dammp_server::cli::run(args));
}
