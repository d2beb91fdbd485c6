//! SCRATCH (worker 20, not to be committed): phase timing of `care` at n = 200.
#![allow(missing_docs, clippy::print_stderr)]
use faer::Mat;
use std::time::Instant;
use testkit::strategies::{random_mat, rng};

#[test]
fn zz_scratch_care_profile() {
    faer::set_global_parallelism(faer::Par::Seq);
    for n in [100usize, 200] {
        let m = n / 10;
        let mut r = rng(5);
        let a = random_mat(&mut r, n, n) * faer::Scale(3.0_f64.sqrt() / (n as f64).sqrt());
        let b = random_mat(&mut r, n, m) * faer::Scale(3.0_f64.sqrt());
        let c = random_mat(&mut r, m, n) * faer::Scale(3.0_f64.sqrt());
        let q = c.transpose() * &c + Mat::<f64>::identity(n, n) * faer::Scale(1e-2);
        let rr = Mat::<f64>::identity(m, m);
        let g = &b * b.transpose();
        let mut h = Mat::<f64>::zeros(2 * n, 2 * n);
        for j in 0..n {
            for i in 0..n {
                h[(i, j)] = a[(i, j)];
                h[(i, j + n)] = -g[(i, j)];
                h[(i + n, j)] = -q[(i, j)];
                h[(i + n, j + n)] = -a[(j, i)];
            }
        }
        let t = Instant::now();
        let mut s = linalg::schur::real_schur(h.as_ref()).unwrap();
        let t_schur = t.elapsed();
        let t = Instant::now();
        let k = linalg::schur::reorder_real_schur(&mut s, linalg::schur::stable_continuous).unwrap();
        let t_reorder = t.elapsed();
        assert_eq!(k, n);
        let t = Instant::now();
        let u11 = s.z.submatrix(0, 0, n, n).to_owned();
        let _rc = linalg::cond::rcond1(u11.as_ref()).unwrap();
        let t_rcond = t.elapsed();
        let t = Instant::now();
        let _ = linalg::schur::real_schur(a.as_ref()).unwrap();
        let t_schur_n = t.elapsed();
        let t = Instant::now();
        let _ = riccati::lyap(a.transpose(), q.as_ref()).unwrap();
        let t_lyap = t.elapsed();
        let t = Instant::now();
        let _ = h.eigenvalues().unwrap();
        let t_faer_eig = t.elapsed();
        let p = riccati::CareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: rr.as_ref(), s: None };
        let t = Instant::now();
        let sol = riccati::care(&p, &riccati::CareOptions::default()).unwrap();
        let t_care = t.elapsed();
        let t = Instant::now();
        let sol0 = riccati::care(&p, &riccati::CareOptions { refine_steps: 0, ..Default::default() }).unwrap();
        let t_care0 = t.elapsed();
        eprintln!(
            "n={n}: care(default)={t_care:?} [steps {} res {:.2e}] care(refine 0)={t_care0:?} [res {:.2e}] | schur(2n)={t_schur:?} reorder={t_reorder:?} rcond={t_rcond:?} schur(n)={t_schur_n:?} lyap(n)={t_lyap:?} faer eigvals(2n)={t_faer_eig:?}",
            sol.refinement_steps, sol.residual, sol0.residual
        );
    }
}
