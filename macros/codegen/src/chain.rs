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
//! and 0 otherwise. For a position task, with G = J Jᵀ, A = adj(G) and w_c = A J_c
//! (Eqs. 6, 15):
//!
//! ∂_k D = tr(A ∂_k G), ∂_k G = M_k + M_kᵀ, M_k = Σ_c T_ck J_cᵀ,
//! ∂_kl D = tr(∂_l A ∂_k G) + 2 Σ_c (w_c · ∂_l T_ck + T_ckᵀ A T_cl),
//!
//! where every Σ_c over c ≤ k, k < c ≤ l and c > l becomes a prefix sum, a difference of
//! prefix sums and a suffix sum, shared by all pairs. A pose task comes down to the same
//! 2 × 2 sums, with another A, plus rank-one terms (`Schur`).

use crate::matrix::{adjugate_matrix, symmetric};
use crate::spec::JointKind;
use crate::sym::{Graph, Id};

type V2 = [Id; 2];
type M2 = [[Id; 2]; 2];

/// ∇D (n) and ∇²D (n × n) from J (m × n, m = 2 or 3), the joint kinds and G = J Jᵀ.
/// With `invariant_base`, J is seen from the first link of a revolute base, D does not
/// depend on θ1, and its row and column are exactly 0. For a pose task D does not depend
/// on the last joint either, and its row and column are exactly 0 too.
///
/// A pose task works on the position rows alone, through the Schur complement of the
/// orientation row's N = eᵀe (see `Schur`): D = N det S with S = G_xy − s sᵀ/N 2 × 2,
/// so every trace is over 2 × 2 matrices, as for a position task, plus rank-one terms.
pub(crate) fn det_derivatives(
    g: &mut Graph,
    jacobian: &[Vec<Id>],
    kinds: &[JointKind],
    gram: &[Vec<Id>],
    invariant_base: bool,
) -> (Vec<Id>, Vec<Vec<Id>>) {
    let n = kinds.len();
    let zero = g.constant(0.0);
    let two = g.constant(2.0);
    let revolute: Vec<bool> = kinds.iter().map(|&k| k == JointKind::Revolute).collect();
    let mut schur = match jacobian.len() {
        2 => None,
        _ => match Schur::new(g, gram, &revolute) {
            Some(s) => Some(s),
            // no revolute joint: the orientation row is 0, and so is D
            None => return (vec![zero; n], vec![vec![zero; n]; n]),
        },
    };
    // A = adj(G) (position), N adj(S) (pose); w_c = A J_c
    let a_pos = match &schur {
        None => block2(&adjugate_matrix(g, gram)),
        Some(s) => s.adj,
    };
    // a pose task's last joint, revolute or prismatic, moves only the last link ℓ_n, so
    // every revolute column's position rows move by the same vector R90 Δℓ_n (prismatic
    // columns, the directions u_c, not at all): J' = E J with E = [[I, R90 Δℓ_n], [0, 1]],
    // det E = 1, and D = det(J' J'ᵀ) is unchanged
    let free_tip = schur.is_some();
    let xy = &jacobian[..2];
    // p_c (revolute) or u_c (prismatic), read off J_c
    let v: Vec<V2> = (0..n)
        .map(|c| {
            if revolute[c] {
                [xy[1][c], g.neg(xy[0][c])]
            } else {
                [xy[0][c], xy[1][c]]
            }
        })
        .collect();
    let r90 = |g: &mut Graph, x: V2| [g.neg(x[1]), x[0]];
    let w: Vec<V2> = (0..n)
        .map(|c| mat2_vec(g, &a_pos, [xy[0][c], xy[1][c]]))
        .collect();

    // inclusive prefix sums over revolute columns: count N, Σ w_c, Σ p_c, Σ J_c
    let mut count = vec![0usize; n];
    let mut w_pre = vec![[zero; 2]; n];
    let mut p_pre = vec![[zero; 2]; n];
    let mut j_pre = vec![[zero; 2]; n];
    let (mut nc, mut ws, mut ps, mut js) = (0, [zero; 2], [zero; 2], [zero; 2]);
    for c in 0..n {
        if revolute[c] {
            nc += 1;
            ws = add2(g, ws, w[c]);
            ps = add2(g, ps, v[c]);
            js = add2(g, js, [xy[0][c], xy[1][c]]);
        }
        (count[c], w_pre[c], p_pre[c], j_pre[c]) = (nc, ws, ps, js);
    }
    // strict suffix sums (c > i): x_c, the pair term of the columns past l, and
    // y_c = T_ck J_cᵀ for a revolute k < c (2 × 2)
    let mut x_suf = vec![zero; n];
    let mut y_suf = vec![[[zero; 2]; 2]; n];
    for i in (0..n.saturating_sub(1)).rev() {
        let c = i + 1;
        let (x, t) = if revolute[c] {
            // T_ck = −p_c, ∂_l T_ck = −R90 p_c = −J_c
            let q = quad(g, &a_pos, v[c], v[c]);
            let wj = dot2(g, w[c], [xy[0][c], xy[1][c]]);
            (g.sub(q, wj), [g.neg(v[c][0]), g.neg(v[c][1])])
        } else {
            // T_ck = R90 u_c, ∂_l T_ck = −u_c
            let ru = r90(g, v[c]);
            let q = quad(g, &a_pos, ru, ru);
            let wu = dot2(g, w[c], v[c]);
            (g.sub(q, wu), ru)
        };
        x_suf[i] = g.add(x, x_suf[c]);
        for a in 0..2 {
            for b in 0..2 {
                let tj = g.mul(t[a], xy[b][c]);
                y_suf[i][a][b] = g.add(tj, y_suf[c][a][b]);
            }
        }
    }
    // N_k p_k − P_k (revolute k): half of ∂_kl D's lead, and part of a pose task's ∂_k s
    // (hash-consed: built where each needs it, the same nodes)
    let half_lead = |g: &mut Graph, k: usize| {
        let nk = g.constant(count[k] as f64);
        let np = [g.mul(nk, v[k][0]), g.mul(nk, v[k][1])];
        sub2(g, np, p_pre[k])
    };

    // ∂_k G_xy = M_k + M_kᵀ; a pose task's ∂_k S from it; ∂_k D = tr(A ∂_k S)
    let d_gram: Vec<Vec<Vec<Id>>> = (0..n)
        .map(|k| {
            let (t, rest) = if revolute[k] {
                ([g.neg(v[k][0]), g.neg(v[k][1])], Some(&y_suf[k]))
            } else {
                (r90(g, v[k]), None)
            };
            let mk: Vec<Vec<Id>> = (0..2)
                .map(|a| {
                    (0..2)
                        .map(|b| {
                            let o = g.mul(t[a], j_pre[k][b]);
                            rest.map_or(o, |y| g.add(o, y[a][b]))
                        })
                        .collect()
                })
                .collect();
            symmetric(2, |a, b| g.add(mk[a][b], mk[b][a]))
        })
        .collect();
    if let Some(s) = schur.as_mut() {
        let half: Vec<V2> = (0..n).map(|k| half_lead(g, k)).collect();
        s.joints(g, &revolute, &count, &half, &v);
    }
    let d_s: Vec<Vec<Vec<Id>>> = match &schur {
        Some(s) => (0..n).map(|k| s.d_s(g, k, &d_gram[k])).collect(),
        None => d_gram,
    };
    let adj_w = trace_weights(g, &a_pos.map(Vec::from));
    let grad: Vec<Id> = (0..n)
        .map(|k| match k {
            0 if invariant_base => zero,
            _ if free_tip && k == n - 1 => zero,
            _ => trace_product(g, &adj_w, &d_s[k]),
        })
        .collect();

    // ∂_kl D
    let d_adj: Vec<Vec<Vec<Id>>> = d_s
        .iter()
        .map(|ds| adjugate_weights(g, ds, schur.as_ref().map_or(1.0, |s| s.count)))
        .collect();
    let a_p: Vec<V2> = (0..n).map(|l| mat2_vec(g, &a_pos, v[l])).collect();
    // revolute k: 2(N_k p_k − P_k) and, per revolute l, 2(P_lᵀ A p_l − W_l · R90 p_l + X_l)
    let lead: Vec<V2> = (0..n)
        .map(|k| {
            let h = half_lead(g, k);
            [g.mul(two, h[0]), g.mul(two, h[1])]
        })
        .collect();
    let tail: Vec<Id> = (0..n)
        .map(|l| {
            let pap = dot2(g, p_pre[l], a_p[l]);
            let rp = [xy[0][l], xy[1][l]];
            let wr = dot2(g, w_pre[l], rp);
            let e = g.sub(pap, wr);
            let t = g.add(e, x_suf[l]);
            let t = g.mul(two, t);
            schur.as_ref().map_or(t, |s| s.tail(g, t, l))
        })
        .collect();
    let a_lead: Vec<V2> = (0..n)
        .map(|l| {
            schur
                .as_ref()
                .map_or(a_p[l], |s| s.lead_weight(g, a_p[l], l))
        })
        .collect();
    let hess = symmetric(n, |k, l| {
        if (invariant_base && k == 0) || (free_tip && l == n - 1) {
            return zero;
        }
        let tr = trace_product(g, &d_adj[l], &d_s[k]);
        // 2 Σ_c (w_c · ∂_l T_ck + T_ckᵀ A T_cl)
        let twice_sum = match (revolute[k], revolute[l]) {
            // a pose task's rank-one terms are folded into a_lead and tail
            (true, true) => {
                let la = dot2(g, lead[k], a_lead[l]);
                g.add(la, tail[l])
            }
            (true, false) | (false, true) => {
                let (a, b) = if revolute[k] { (k, l) } else { (l, k) };
                let aru = {
                    let ru = r90(g, v[b]);
                    mat2_vec(g, &a_pos, ru)
                };
                let s = if a < b {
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
                };
                let u_b = (a < b).then(|| (count[b], v[b]));
                schur.as_ref().map_or(s, |sc| sc.pair(g, s, k, l, u_b))
            }
            (false, false) => {
                let nmin = g.constant(2.0 * count[k.min(l)] as f64);
                let (rk, rl) = (r90(g, v[k]), r90(g, v[l]));
                let q = quad(g, &a_pos, rk, rl);
                let q = g.mul(nmin, q);
                schur.as_ref().map_or(q, |sc| sc.pair(g, q, k, l, None))
            }
        };
        g.add(tr, twice_sum)
    });
    (grad, hess)
}

/// A pose task through the Schur complement of its orientation row. The row is e (1 on
/// revolute joints, 0 on prismatic ones) and constant, so with N = eᵀe and s = J_xy e,
///
/// G = [[G_xy, s], [sᵀ, N]], D = N det S, S = G_xy − s sᵀ/N (2 × 2),
///
/// ∂_k D = tr(A ∂_k S) and ∂_kl D = N tr(adj(∂_l S) ∂_k S) + tr(A ∂_kl S) with
/// A = N adj(S) = adj(N G_xy − s sᵀ), where ∂_k S = ∂_k G_xy − (∂_k s sᵀ + s ∂_k sᵀ)/N and
///
/// tr(A ∂_kl S) = tr(A ∂_kl G_xy) − 2 (A s/N)·∂_kl s − (2/N) ∂_k sᵀ A ∂_l s.
///
/// The first term is the position task's chain sum with this A. ∂_k s = Σ_c T_ck over
/// revolute c is −(N_k p_k − P_k + P) for a revolute k (P = Σ p_c) and N_k R90 u_k for a
/// prismatic one, and ∂_kl s = R90 ∂_l s for revolute k ≤ l, so for revolute pairs the
/// rank-one terms fold into per-joint vectors: a 2 × 2 trace and one dot product a pair,
/// where the 3 × 3 form took a six-entry trace and a 3 × 3 adjugate's derivative a joint.
struct Schur {
    /// N = eᵀe, the number of revolute joints.
    count: f64,
    /// A = adj(N G_xy − s sᵀ).
    adj: M2,
    /// σ = s/N.
    sigma: V2,
    /// P = Σ p_c over revolute c.
    p_total: V2,
    /// 2 A σ.
    two_a_sigma: V2,
    /// What multiplies −∂_l s in the tail: 2 A P/N − R90ᵀ(2 A σ).
    tail_weight: V2,
    /// Per joint: m_k = −∂_k s ([`Schur::joints`]).
    m: Vec<V2>,
    /// Per joint: v_k = A ∂_k s / N.
    v: Vec<V2>,
}

impl Schur {
    fn new(g: &mut Graph, gram: &[Vec<Id>], revolute: &[bool]) -> Option<Schur> {
        let count = revolute.iter().filter(|&&r| r).count() as f64;
        if count == 0.0 {
            return None;
        }
        let s = [gram[0][2], gram[1][2]];
        let nc = g.constant(count);
        let ns = symmetric(2, |a, b| {
            let ng = g.mul(nc, gram[a][b]);
            let ss = g.mul(s[a], s[b]);
            g.sub(ng, ss)
        });
        let adj = block2(&adjugate_matrix(g, &ns));
        let inv = g.constant(1.0 / count);
        let sigma = [g.mul(inv, s[0]), g.mul(inv, s[1])];
        // s = Σ J_c = R90 P over revolute c
        let p_total = [s[1], g.neg(s[0])];
        let a_sigma = mat2_vec(g, &adj, sigma);
        let two = g.constant(2.0);
        let two_a_sigma = [g.mul(two, a_sigma[0]), g.mul(two, a_sigma[1])];
        let two_inv = g.constant(2.0 / count);
        let a_p = mat2_vec(g, &adj, p_total);
        let b = [g.mul(two_inv, a_p[0]), g.mul(two_inv, a_p[1])];
        // R90ᵀ u = (u_1, −u_0)
        let rt = [two_a_sigma[1], g.neg(two_a_sigma[0])];
        let tail_weight = sub2(g, b, rt);
        Some(Schur {
            count,
            adj,
            sigma,
            p_total,
            two_a_sigma,
            tail_weight,
            m: Vec::new(),
            v: Vec::new(),
        })
    }

    /// The per-joint terms: m_k = −∂_k s, which is N_k p_k − P_k + P for a revolute k
    /// (from its `half_lead`) and −N_k R90 u_k for a prismatic one, and v_k = −A m_k/N.
    fn joints(&mut self, g: &mut Graph, revolute: &[bool], count: &[usize], half: &[V2], v: &[V2]) {
        self.m = (0..v.len())
            .map(|k| {
                if revolute[k] {
                    add2(g, half[k], self.p_total)
                } else {
                    // R90 u = (−u_1, u_0)
                    let c = g.constant(-(count[k] as f64));
                    let ny = g.neg(v[k][1]);
                    [g.mul(c, ny), g.mul(c, v[k][0])]
                }
            })
            .collect();
        let c = g.constant(-1.0 / self.count);
        self.v = self
            .m
            .iter()
            .map(|&m| {
                let am = mat2_vec(g, &self.adj, m);
                [g.mul(c, am[0]), g.mul(c, am[1])]
            })
            .collect();
    }

    /// ∂_k S = ∂_k G_xy + (m_k σᵀ + σ m_kᵀ).
    fn d_s(&self, g: &mut Graph, k: usize, d_gram: &[Vec<Id>]) -> Vec<Vec<Id>> {
        let m = self.m[k];
        symmetric(2, |a, b| {
            let x = g.mul(m[a], self.sigma[b]);
            let y = g.mul(self.sigma[a], m[b]);
            let r = g.add(x, y);
            g.add(d_gram[a][b], r)
        })
    }

    /// What a revolute pair's lead multiplies: A p_l + v_l.
    fn lead_weight(&self, g: &mut Graph, a_p: V2, l: usize) -> V2 {
        add2(g, a_p, self.v[l])
    }

    /// A revolute l's tail with its rank-one terms: − tail_weight · m_l.
    fn tail(&self, g: &mut Graph, tail: Id, l: usize) -> Id {
        let t = dot2(g, self.tail_weight, self.m[l]);
        g.sub(tail, t)
    }

    /// A pair with a prismatic joint: `sum` − 2 (A σ)·∂_kl s − (2/N) ∂_k sᵀ A ∂_l s, where
    /// ∂_kl s = −N_b u_b for a revolute a before a prismatic b and 0 otherwise.
    fn pair(&self, g: &mut Graph, sum: Id, k: usize, l: usize, u_b: Option<(usize, V2)>) -> Id {
        // −(2/N) ∂_k sᵀ A ∂_l s = 2 m_k · v_l
        let mv = dot2(g, self.m[k], self.v[l]);
        let two = g.constant(2.0);
        let mv = g.mul(two, mv);
        let sum = g.add(sum, mv);
        match u_b {
            Some((count, u)) => {
                let c = g.constant(count as f64);
                let au = dot2(g, self.two_a_sigma, u);
                let t = g.mul(c, au);
                g.add(sum, t)
            }
            None => sum,
        }
    }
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

fn mat2_vec(g: &mut Graph, a: &M2, x: V2) -> V2 {
    [dot2(g, a[0], x), dot2(g, a[1], x)]
}

/// xᵀ A y for a 2 × 2 A.
fn quad(g: &mut Graph, a: &M2, x: V2, y: V2) -> Id {
    let ay = mat2_vec(g, a, y);
    dot2(g, x, ay)
}

/// A 2 × 2 matrix of ids as an array.
fn block2(a: &[Vec<Id>]) -> M2 {
    [[a[0][0], a[0][1]], [a[1][0], a[1][1]]]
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

/// c·adj(X) for a symmetric 2 × 2 X = [[x, y], [y, z]] as [`trace_weights`]:
/// [[c z, −2c y], [−2c y, c x]]. adj is linear in X, so with X = ∂_l G this is
/// c·∂_l adj(G).
fn adjugate_weights(g: &mut Graph, x: &[Vec<Id>], c: f64) -> Vec<Vec<Id>> {
    let (d, o) = (g.constant(c), g.constant(-2.0 * c));
    let (d0, off, d1) = (g.mul(d, x[1][1]), g.mul(o, x[0][1]), g.mul(d, x[0][0]));
    vec![vec![d0, off], vec![off, d1]]
}

#[cfg(test)]
mod tests {
    use crate::model::Model;
    use crate::spec::{ArmSpec, JointKind, JointSpec, Task, Value};

    fn arm(task: Task, kinds: &[JointKind]) -> Model {
        let joint = |(i, &kind): (usize, &JointKind)| JointSpec {
            kind,
            a: Value::Const(0.4 + 0.3 * i as f64),
            theta: Value::Const(0.2 * i as f64),
        };
        Model::build(&ArmSpec {
            task,
            joints: kinds.iter().enumerate().map(joint).collect(),
            params: vec![],
            criterion: Default::default(),
            limits: vec![],
        })
    }

    #[test]
    fn a_pose_arms_last_joint_leaves_d_unchanged() {
        use JointKind::{Prismatic as P, Revolute as R};
        let q = [0.3, -1.1, 0.7, 1.9, -0.4];
        for kinds in [
            [R, R, R, R, R],
            [R, P, R, R, R],
            [P, R, R, P, R],
            [R, R, P, R, P],
        ] {
            let m = arm(Task::Pose, &kinds);
            let n = kinds.len();
            // structurally zero, not rounding noise
            assert_eq!(m.graph.as_const(m.gradient[n - 1]), Some(0.0), "{kinds:?}");
            for k in 0..n {
                assert_eq!(m.graph.as_const(m.hessian[k][n - 1]), Some(0.0));
            }
            // and D by Cauchy–Binet, which does not use the shortcut, agrees
            let d = |t: f64| {
                let mut q = q;
                q[n - 1] = t;
                m.graph.eval(&q, &[])[m.det_jjt.0 as usize]
            };
            for t in [-2.0, 0.5, 3.0] {
                assert!(
                    (d(t) - d(q[n - 1])).abs() <= 1e-12 * d(q[n - 1]),
                    "{kinds:?}"
                );
            }
        }
        // not so for the joint before it, nor for a position task's last joint
        let m = arm(Task::Pose, &[R, R, R, R, R]);
        assert_eq!(m.graph.as_const(m.gradient[3]), None);
        let m = arm(Task::Position, &[R, R, R, R, R]);
        assert_eq!(m.graph.as_const(m.gradient[4]), None);
    }
}
