use engine::knot::*;
#[test]
fn scratch() {
    let t = table::table();
    for name in ["3_1", "4_1", "5_1", "5_2", "6_1", "7_4", "8_20", "10_132", "12n_25"] {
        let e = t.get(name).unwrap();
        let c = braid_closure(&e.braid, 6);
        let mut a = KnotAnalyzer::new(KnotOptions::default());
        let r = a.analyze_ring(&c).unwrap();
        println!("{name}: {} {:?} cand {:?} alex {:?} (table {:?}) jones {:?} table {}", r.knot, r.chirality, r.candidates, r.alexander, e.alexander.coeffs(), r.jones, e.jones);
    }
}
