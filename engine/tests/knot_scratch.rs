use engine::knot::*;
#[test]
fn scratch() {
    let e = table::table().get("3_1").unwrap();
    let ring = knot_curve(&e.braid, false, 300, 0.03, 11);
    for cut in [1usize, 3, 5, 10, 20] {
        let open = &ring[..ring.len() - cut];
        for cl in [Closure::Direct, Closure::MinimallyInterfering, Closure::Outside] {
            let r = KnotAnalyzer::new(KnotOptions { closure: cl, locate: false }).analyze_open(open).unwrap();
            println!("cut {cut} {cl:?}: {} {}", r.knot, r.crossings);
        }
    }
}
