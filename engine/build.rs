//! Pre-parses the knot table's index at build time (`OUT_DIR/knot_index.rs`): where each
//! prime's line lies in the embedded text, the two-factor composites, and sorted lookups by
//! name and by Alexander polynomial. `runner knots` then starts without scanning the 544 KB
//! text; entries are still parsed from it on first use. The composites follow the rule in
//! `src/knot/table.rs`: primes i ≤ j, at most 12 crossings in all, the second mirrored too when
//! both are chiral, ordered by crossing number (stable).

use std::fmt::Write as _;

const MAX_COMPOSITE_CROSSINGS: u32 = 12;

fn main() {
    let path = "data/knot_table.txt";
    println!("cargo:rerun-if-changed={path}");
    println!("cargo:rerun-if-changed=build.rs");
    let dest = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("knot_index.rs");
    if std::env::var_os("CARGO_FEATURE_KNOT_TABLE").is_none() {
        std::fs::write(dest, "").unwrap();
        return;
    }
    let data = std::fs::read_to_string(path).expect("engine/data/knot_table.txt");
    struct Prime {
        name: String,
        crossings: u32,
        chiral: bool,
        alexander: Vec<i128>,
        range: (usize, usize),
    }
    let mut primes = Vec::new();
    let mut offset = 0;
    for raw in data.split_inclusive('\n') {
        let line = raw.trim_end_matches('\n');
        let start = offset;
        offset += raw.len();
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(' ').collect();
        assert_eq!(f.len(), 9, "knot table line: {line}");
        let alexander = f[5]
            .strip_prefix("0:")
            .expect("normalised Alexander polynomial")
            .split(',')
            .map(|c| c.parse().expect("coefficient"))
            .collect();
        primes.push(Prime {
            name: f[0].to_string(),
            crossings: f[1].parse().expect("crossings"),
            chiral: f[2] == "c",
            alexander,
            range: (start, start + line.len()),
        });
    }
    let key = |p: &[i128]| {
        p.iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let mul = |a: &[i128], b: &[i128]| {
        let mut c = vec![0i128; a.len() + b.len() - 1];
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                c[i + j] += x * y;
            }
        }
        c
    };
    // Entry k: 0 the unknot, 1..=P the primes, then the composites.
    let mut names: Vec<(String, usize)> = vec![("0_1".into(), 0)];
    let mut by_alexander: std::collections::BTreeMap<String, Vec<usize>> = Default::default();
    by_alexander.entry("1".into()).or_default().push(0);
    for (k, p) in primes.iter().enumerate() {
        names.push((p.name.clone(), k + 1));
        by_alexander
            .entry(key(&p.alexander))
            .or_default()
            .push(k + 1);
    }
    let small = primes
        .iter()
        .take_while(|p| p.crossings + 3 <= MAX_COMPOSITE_CROSSINGS)
        .count();
    let mut composites: Vec<(u32, usize, usize, bool)> = Vec::new();
    for i in 1..=small {
        for j in i..=small {
            let (a, b) = (&primes[i - 1], &primes[j - 1]);
            if a.crossings + b.crossings > MAX_COMPOSITE_CROSSINGS {
                continue;
            }
            let mirrors: &[bool] = if a.chiral && b.chiral {
                &[false, true]
            } else {
                &[false]
            };
            for &m in mirrors {
                composites.push((a.crossings + b.crossings, i, j, m));
            }
        }
    }
    composites.sort_by_key(|c| c.0);
    for (n, &(_, i, j, m)) in composites.iter().enumerate() {
        let k = primes.len() + 1 + n;
        let (a, b) = (&primes[i - 1], &primes[j - 1]);
        // Products of normalised polynomials (constant term positive) are normalised.
        by_alexander
            .entry(key(&mul(&a.alexander, &b.alexander)))
            .or_default()
            .push(k);
        names.push((
            format!("{}#{}{}", a.name, if m { "-" } else { "" }, b.name),
            k,
        ));
    }
    names.sort();
    assert!(names.len() < u16::MAX as usize);

    let mut out = String::new();
    writeln!(
        out,
        "/// Byte range of each prime's line in `DATA`, table order."
    )
    .unwrap();
    writeln!(
        out,
        "static PRIME_LINES: [(u32, u32); {}] = [",
        primes.len()
    )
    .unwrap();
    for p in &primes {
        writeln!(out, "    ({}, {}),", p.range.0, p.range.1).unwrap();
    }
    writeln!(out, "];").unwrap();
    writeln!(
        out,
        "/// Two-factor composites `(i, j, second mirrored)`, table order."
    )
    .unwrap();
    writeln!(
        out,
        "static COMPOSITES: [(u16, u16, bool); {}] = [",
        composites.len()
    )
    .unwrap();
    for &(_, i, j, m) in &composites {
        writeln!(out, "    ({i}, {j}, {m}),").unwrap();
    }
    writeln!(out, "];").unwrap();
    writeln!(
        out,
        "/// Alexander coefficients (`1,-1,1`) → entries, sorted by key."
    )
    .unwrap();
    writeln!(
        out,
        "static BY_ALEXANDER: [(&str, &[usize]); {}] = [",
        by_alexander.len()
    )
    .unwrap();
    for (k, v) in &by_alexander {
        let list: Vec<String> = v.iter().map(|x| x.to_string()).collect();
        writeln!(out, "    (\"{k}\", &[{}]),", list.join(", ")).unwrap();
    }
    writeln!(out, "];").unwrap();
    writeln!(out, "/// Entry names → entries, sorted by name.").unwrap();
    writeln!(out, "static BY_NAME: [(&str, u16); {}] = [", names.len()).unwrap();
    for (name, k) in &names {
        writeln!(out, "    (\"{name}\", {k}),").unwrap();
    }
    writeln!(out, "];").unwrap();
    std::fs::write(dest, out).unwrap();
}
