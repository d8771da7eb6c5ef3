//! ∇D and ∇²D of D = det(J Jᵀ) in O(n²) operations, from prefix and suffix sums along
//! the chain. Differentiating det(J Jᵀ) generically costs O(n³): every ∂²G/∂θ_k∂θ_l is
//! a sum over the n columns. In a planar chain those sums split at k and l.
//!
//! Columns (position rows; the pose row of J is 1 or 0 and constant): a revolute joint c
//! has J_c = R90 p_c with p_c = Σ_{j≥c} ℓ_j, a prismatic one J_c = u_c, its unit link
//! direction. Their derivatives T_ck = ∂J_c/∂θ_k and ∂T_ck/∂θ_l are
//!
//! | c | k | T_ck | | c | k, l | ∂T_ck/∂θ_l |
//! |---|---|---|---|---|---|---|
//! | R | R | −p_max(c,k) | | R | R, R | −R90 p_max(c,k,l) |
//! | R | P, k > c | R90 u_k | | R | R, P with l > max(c,k) | −u_l |
//! | P | R, k < c | R90 u_c | | P | R, R both < c | −u_c |
//!
//! and 0 otherwise. With G = J Jᵀ, A = adj(G) and w_c = A J_c (Eqs. 6, 15):
//!
//! ∂_k D = tr(A ∂_k G), ∂_k G = M_k + M_kᵀ, M_k = Σ_c T_ck J_cᵀ,
//! ∂_kl D = tr(∂_l A ∂_k G) + 2 Σ_c (w_c · ∂_l T_ck + T_ckᵀ A T_cl),
//!
//! where every Σ_c over c ≤ k, k < c ≤ l and c > l becomes a prefix sum, a difference of
//! prefix sums and a suffix sum, shared by all pairs.

use crate::matrix::{adjugate_matrix, symmetric};
use crate::spec::JointKind;
use crate::sym::{Graph, Id};

type V2 = [Id; 2];

/// ∇D (n) and ∇²D (n × n) from J (m × n, m = 2 or 3), the joint kinds and G = J Jᵀ.
/// With `invariant_base`, J is seen from the first link of a revolute base, D does not
/// depend on θ1, and its row and column are exactly 0.
pub(crate) fn det_derivatives(
    g: &mut Graph,
    jacobian: &[Vec<Id>],
    kinds: &[JointKind],
    gram: &[Vec<Id>],
    invariant_base: bool,
) -> (Vec<Id>, Vec<Vec<Id>>) {
    let (m, n) = (jacobian.len(), kinds.len());
    let zero = g.constant(0.0);
    let two = g.constant(2.0);
    let adj = adjugate_matrix(g, gram);
    let revolute: Vec<bool> = kinds.iter().map(|&k| k == JointKind::Revolute).collect();
    let col = |c: usize| -> Vec<Id> { jacobian.iter().map(|row| row[c]).collect() };
    // p_c (revolute) or u_c (prismatic), read off J_c
    let v: Vec<V2> = (0..n)
        .map(|c| {
            if revolute[c] {
                [jacobian[1][c], g.neg(jacobian[0][c])]
            } else {
                [jacobian[0][c], jacobian[1][c]]
            }
        })
        .collect();
    let r90 = |g: &mut Graph, x: V2| [g.neg(x[1]), x[0]];
    let w: Vec<Vec<Id>> = (0..n).map(|c| mat_vec(g, &adj, &col(c))).collect();
    let a_pos = [[adj[0][0], adj[0][1]], [adj[1][0], adj[1][1]]];

    // inclusive prefix sums over revolute columns: count N, Σ w_c, Σ p_c, Σ J_c
    let mut count = vec![0usize; n];
    let mut w_pre = vec![[zero; 2]; n];
    let mut p_pre = vec![[zero; 2]; n];
    let mut j_pre = vec![vec![zero; m]; n];
    let (mut nc, mut ws, mut ps, mut js) = (0, [zero; 2], [zero; 2], vec![zero; m]);
    for c in 0..n {
        if revolute[c] {
            nc += 1;
            ws = add2(g, ws, [w[c][0], w[c][1]]);
            ps = add2(g, ps, v[c]);
            js = (0..m).map(|a| g.add(js[a], jacobian[a][c])).collect();
        }
        (count[c], w_pre[c], p_pre[c], j_pre[c]) = (nc, ws, ps, js.clone());
    }
    // strict suffix sums (c > i): x_c, the pair term of the columns past l, and
    // y_c = T_ck J_cᵀ for a revolute k < c (2 × m)
    let mut x_suf = vec![zero; n];
    let mut y_suf = vec![vec![vec![zero; m]; 2]; n];
    for i in (0..n.saturating_sub(1)).rev() {
        let c = i + 1;
        let (x, t) = if revolute[c] {
            // T_ck = −p_c, ∂_l T_ck = −R90 p_c = −J_c
            let q = quad(g, &a_pos, v[c], v[c]);
            let wj = dot2(g, [w[c][0], w[c][1]], [jacobian[0][c], jacobian[1][c]]);
            (g.sub(q, wj), [g.neg(v[c][0]), g.neg(v[c][1])])
        } else {
            // T_ck = R90 u_c, ∂_l T_ck = −u_c
            let ru = r90(g, v[c]);
            let q = quad(g, &a_pos, ru, ru);
            let wu = dot2(g, [w[c][0], w[c][1]], v[c]);
            (g.sub(q, wu), ru)
        };
        x_suf[i] = g.add(x, x_suf[c]);
        for a in 0..2 {
            for b in 0..m {
                let tj = g.mul(t[a], jacobian[b][c]);
                y_suf[i][a][b] = g.add(tj, y_suf[c][a][b]);
            }
        }
    }

    // ∂_k G = M_k + M_kᵀ and ∂_k D = 2 tr(A M_k)
    let d_gram: Vec<Vec<Vec<Id>>> = (0..n)
        .map(|k| {
            let (t, rest) = if revolute[k] {
                ([g.neg(v[k][0]), g.neg(v[k][1])], Some(&y_suf[k]))
            } else {
                (r90(g, v[k]), None)
            };
            let mk: Vec<Vec<Id>> = (0..m)
                .map(|a| {
                    (0..m)
                        .map(|b| match a {
                            2 => zero,
                            _ => {
                                let o = g.mul(t[a], j_pre[k][b]);
                                rest.map_or(o, |y| g.add(o, y[a][b]))
                            }
                        })
                        .collect()
                })
                .collect();
            symmetric(m, |a, b| g.add(mk[a][b], mk[b][a]))
        })
        .collect();
    let adj_w = trace_weights(g, &adj);
    let grad: Vec<Id> = (0..n)
        .map(|k| match k {
            0 if invariant_base => zero,
            _ => trace_product(g, &adj_w, &d_gram[k]),
        })
        .collect();

    // ∂_kl D
    let d_adj: Vec<Vec<Vec<Id>>> = d_gram
        .iter()
        .map(|dg| {
            let da = adjugate_direction(g, gram, dg);
            trace_weights(g, &da)
        })
        .collect();
    let a_p: Vec<V2> = (0..n).map(|l| mat2_vec(g, &a_pos, v[l])).collect();
    // revolute k: 2(N_k p_k − P_k) and, per revolute l, 2(P_lᵀ A p_l − W_l · R90 p_l + X_l)
    let lead: Vec<V2> = (0..n)
        .map(|k| {
            let nk = g.constant(count[k] as f64);
            let np = [g.mul(nk, v[k][0]), g.mul(nk, v[k][1])];
            let lead = sub2(g, np, p_pre[k]);
            [g.mul(two, lead[0]), g.mul(two, lead[1])]
        })
        .collect();
    let tail: Vec<Id> = (0..n)
        .map(|l| {
            let pap = dot2(g, p_pre[l], a_p[l]);
            let rp = [jacobian[0][l], jacobian[1][l]];
            let wr = dot2(g, w_pre[l], rp);
            let e = g.sub(pap, wr);
            let t = g.add(e, x_suf[l]);
            g.mul(two, t)
        })
        .collect();
    let hess = symmetric(n, |k, l| {
        if invariant_base && k == 0 {
            return zero;
        }
        let tr = trace_product(g, &d_adj[l], &d_gram[k]);
        // 2 Σ_c (w_c · ∂_l T_ck + T_ckᵀ A T_cl)
        let twice_sum = match (revolute[k], revolute[l]) {
            (true, true) => {
                let la = dot2(g, lead[k], a_p[l]);
                g.add(la, tail[l])
            }
            (true, false) | (false, true) => {
                let (a, b) = if revolute[k] { (k, l) } else { (l, k) };
                let aru = {
                    let ru = r90(g, v[b]);
                    mat2_vec(g, &a_pos, ru)
                };
                if a < b {
                    // −2 W_b·u_b − 2(N_a p_a − P_a + P_b)ᵀ A R90 u_b
                    let w_b = [g.mul(two, w_pre[b][0]), g.mul(two, w_pre[b][1])];
                    let s1 = dot2(g, w_b, v[b]);
                    let p_b = [g.mul(two, p_pre[b][0]), g.mul(two, p_pre[b][1])];
                    let mid = add2(g, lead[a], p_b);
                    let s2 = dot2(g, mid, aru);
                    let s = g.add(s1, s2);
                    g.neg(s)
                } else {
                    // −2 N_b p_aᵀ A R90 u_b
                    let nb = g.constant(-2.0 * count[b] as f64);
                    let s2 = dot2(g, v[a], aru);
                    g.mul(nb, s2)
                }
            }
            (false, false) => {
                let nmin = g.constant(2.0 * count[k.min(l)] as f64);
                let (rk, rl) = (r90(g, v[k]), r90(g, v[l]));
                let q = quad(g, &a_pos, rk, rl);
                g.mul(nmin, q)
            }
        };
        g.add(tr, twice_sum)
    });
    (grad, hess)
}

fn add2(g: &mut Graph, a: V2, b: V2) -> V2 {
    [g.add(a[0], b[0]), g.add(a[1], b[1])]
}

fn sub2(g: &mut Graph, a: V2, b: V2) -> V2 {
    [g.sub(a[0], b[0]), g.sub(a[1], b[1])]
}

fn dot2(g: &mut Graph, a: V2, b: V2) -> Id {
    let (x, y) = (g.mul(a[0], b[0]), g.mul(a[1], b[1]));
    g.add(x, y)
}

fn mat2_vec(g: &mut Graph, a: &[[Id; 2]; 2], x: V2) -> V2 {
    [dot2(g, a[0], x), dot2(g, a[1], x)]
}

/// xᵀ A y for the position block A.
fn quad(g: &mut Graph, a: &[[Id; 2]; 2], x: V2, y: V2) -> Id {
    let ay = mat2_vec(g, a, y);
    dot2(g, x, ay)
}

fn mat_vec(g: &mut Graph, a: &[Vec<Id>], x: &[Id]) -> Vec<Id> {
    a.iter()
        .map(|row| {
            let terms: Vec<Id> = row.iter().zip(x).map(|(&r, &v)| g.mul(r, v)).collect();
            g.sum(terms)
        })
        .collect()
}

/// X with its off-diagonal entries doubled, the weights of [`trace_product`].
fn trace_weights(g: &mut Graph, x: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let two = g.constant(2.0);
    symmetric(
        x.len(),
        |a, b| if a == b { x[a][a] } else { g.mul(two, x[a][b]) },
    )
}

/// tr(X Y) for symmetric X and Y, from X's [`trace_weights`] `xw`: one product per entry
/// of the upper triangle.
fn trace_product(g: &mut Graph, xw: &[Vec<Id>], y: &[Vec<Id>]) -> Id {
    let m = xw.len();
    let terms: Vec<Id> = (0..m)
        .flat_map(|a| (a..m).map(move |b| (a, b)))
        .map(|(a, b)| g.mul(xw[a][b], y[a][b]))
        .collect();
    g.sum(terms)
}

/// The derivative of adj(G) along dG (symmetric, m = 2 or 3): adj is linear in G for
/// m = 2 and quadratic for m = 3, so this is the product rule on each cofactor.
fn adjugate_direction(g: &mut Graph, gram: &[Vec<Id>], dg: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let m = gram.len();
    symmetric(m, |i, j| {
        // cofactor (j, i): rows ≠ j, columns ≠ i
        let rows: Vec<usize> = (0..m).filter(|&r| r != j).collect();
        let cols: Vec<usize> = (0..m).filter(|&c| c != i).collect();
        let d = match m {
            2 => dg[rows[0]][cols[0]],
            _ => {
                let (r0, r1, c0, c1) = (rows[0], rows[1], cols[0], cols[1]);
                let t = [
                    g.mul(dg[r0][c0], gram[r1][c1]),
                    g.mul(gram[r0][c0], dg[r1][c1]),
                ];
                let u = [
                    g.mul(dg[r0][c1], gram[r1][c0]),
                    g.mul(gram[r0][c1], dg[r1][c0]),
                ];
                let (ts, us) = (g.sum(t), g.sum(u));
                g.sub(ts, us)
            }
        };
        if (i + j).is_multiple_of(2) {
            d
        } else {
            g.neg(d)
        }
    })
}
