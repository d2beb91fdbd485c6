use statespace::Ss;
use synth::{HinfOptions, HinfProblem, hinfsyn};
use testkit::strategies::{random_mat, rng};
fn random_plant(seed: u64, n: usize, m1: usize, m2: usize, p1: usize, p2: usize) -> Ss {
    let mut r = rng(seed);
    let a = random_mat(&mut r, n, n);
    let b = random_mat(&mut r, n, m1 + m2);
    let c = random_mat(&mut r, p1 + p2, n);
    let mut d = random_mat(&mut r, p1 + p2, m1 + m2) * 0.5;
    for i in 0..m2 { d[(p1 - m2 + i, m1 + i)] += 1.0; }
    for i in 0..p2 { d[(p1 + i, m1 - p2 + i)] += 1.0; }
    Ss::new(a, b, c, d).unwrap()
}
#[test]
fn dbg() {
    let mut out = String::new();
    let p = random_plant(14588041041497586742, 3, 2, 1, 1, 1);
    let sol = hinfsyn(&HinfProblem { plant: &p, nmeas: 1, ncon: 1 }, &HinfOptions::default()).unwrap();
    let h = statespace::norm::hinfnorm(&sol.closed_loop, 1e-9).unwrap();
    out += &format!("gamma {} norm {} rcz {} rho {} D {:?}\n", sol.gamma, h.norm, sol.rcond_coupling, sol.rho_xy, p.d());
    for f in [1.0001, 1.001, 1.01, 1.1, 2.0] {
        let g = sol.gamma * f;
        let s2 = hinfsyn(&HinfProblem { plant: &p, nmeas: 1, ncon: 1 }, &HinfOptions { gamma_range: Some((g, g)), ..Default::default() }).unwrap();
        let h = statespace::norm::hinfnorm(&s2.closed_loop, 1e-9).unwrap();
        out += &format!("  at {g}: norm {} peak {} stable {}\n", h.norm, h.peak_frequency, statespace::analysis::is_stable(&s2.closed_loop).unwrap());
    }
    // zero D22
    let mut d = p.d().to_owned(); d[(1, 2)] = 0.0;
    let p0 = p.rebuild(p.a().to_owned(), p.b().to_owned(), p.c().to_owned(), d).unwrap();
    let s0 = hinfsyn(&HinfProblem { plant: &p0, nmeas: 1, ncon: 1 }, &HinfOptions::default()).unwrap();
    let h0 = statespace::norm::hinfnorm(&s0.closed_loop, 1e-9).unwrap();
    out += &format!("D22=0: gamma {} norm {}\n", s0.gamma, h0.norm);
    let mut d = p.d().to_owned(); d[(0, 0)] = 0.0; d[(0,1)] = 0.0;
    let p1 = p.rebuild(p.a().to_owned(), p.b().to_owned(), p.c().to_owned(), d).unwrap();
    let s1 = hinfsyn(&HinfProblem { plant: &p1, nmeas: 1, ncon: 1 }, &HinfOptions::default()).unwrap();
    let h1 = statespace::norm::hinfnorm(&s1.closed_loop, 1e-9).unwrap();
    out += &format!("D11=0: gamma {} norm {}\n", s1.gamma, h1.norm);
    panic!("{out}");
}
