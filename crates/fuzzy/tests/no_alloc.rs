//! `Engine::evaluate` performs no heap allocation (counted with a global allocator).

use fuzzy::fll::from_fll;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn evaluate_allocates_nothing() {
    let names = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"];
    let mut fll = String::from("Engine: e\n");
    for v in ["a", "b"] {
        fll.push_str(&format!("InputVariable: {v}\n  range: -3 3\n"));
        for (i, n) in names.iter().enumerate() {
            let c = i as f64 - 3.0;
            fll.push_str(&format!(
                "  term: {n} Triangle {} {c} {}\n",
                c - 1.0,
                c + 1.0
            ));
        }
    }
    fll.push_str("OutputVariable: y\n  range: -3 3\n  default: 0\n");
    for (i, n) in names.iter().enumerate() {
        let c = i as f64 - 3.0;
        fll.push_str(&format!(
            "  term: {n} Triangle {} {c} {}\n",
            c - 1.0,
            c + 1.0
        ));
    }
    fll.push_str("RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n");
    for (i, a) in names.iter().enumerate() {
        for (j, b) in names.iter().enumerate() {
            let k = (i + j).saturating_sub(3).min(6);
            fll.push_str(&format!(
                "  rule: if a is {} and b is {} then y is {}\n",
                a, b, names[k]
            ));
        }
    }
    let mut e = from_fll(&fll).unwrap();
    e.evaluate(&[0.3, -1.7]).unwrap();
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut sum = 0.0;
    for k in 0..1000 {
        let x = -3.0 + 6.0 * (k as f64) / 999.0;
        sum += e.evaluate(&[x, 0.7 * x - 0.4]).unwrap()[0].value;
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "evaluate allocated");
}
