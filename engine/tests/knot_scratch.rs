use engine::knot::*;
#[test]
fn scratch() {
    let t = table::table();
    let mut bad = 0;
    for e in t.entries.iter().filter(|e| e.is_prime() && e.crossings <= 10) {
        let c = braid_closure(&e.braid, 6);
        let mut a = KnotAnalyzer::new(KnotOptions::default());
        let d = a.ring_diagram(&c).unwrap();
        let s = engine::knot::diagram_signature(&d);
        if s != e.signature { bad += 1; if bad < 10 { println!("{} sig {} table {} crossings {}", e.name, s, e.signature, d.crossings()); } }
    }
    println!("bad {bad}");
}
