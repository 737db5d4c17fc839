//! Writes a generated map as a text grid: `genmap KIND WIDTH HEIGHT SEED`
//! (kinds: noise, caves, platformer, solid, checker). Used to make the bundled
//! examples in testdata/ and maps for benchmarking the CLI.
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() != 4 {
        eprintln!("usage: genmap KIND WIDTH HEIGHT SEED");
        std::process::exit(2);
    }
    let kind = testkit::MapKind::ALL
        .into_iter()
        .find(|k| k.name() == args[0])
        .unwrap_or_else(|| panic!("unknown kind {}", args[0]));
    let n = |i: usize| {
        args[i]
            .parse::<u64>()
            .unwrap_or_else(|_| panic!("{} is not a number", args[i]))
    };
    let grid = kind.generate(n(1) as u32, n(2) as u32, n(3));
    print!("{}", testkit::picture(&grid));
}
