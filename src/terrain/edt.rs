//! Exact Euclidean distance transform of a binary grid (Felzenszwalb & Huttenlocher 2012,
//! "Distance transforms of sampled functions"): the lower envelope of parabolas, one pass per
//! axis, O(n) per row.

/// Squared distance, in cells, from every cell centre to the nearest `occupied` cell centre;
/// `f32::INFINITY` everywhere when nothing is occupied. `occupied` is row-major `nx × ny`.
pub fn squared_edt(occupied: &[bool], nx: usize, ny: usize) -> Vec<f32> {
    let mut grid: Vec<f32> = occupied
        .iter()
        .map(|&o| if o { 0.0 } else { f32::INFINITY })
        .collect();
    let n = nx.max(ny);
    let mut f = vec![0.0f32; n];
    let mut d = vec![0.0f32; n];
    let mut v = vec![0usize; n];
    let mut z = vec![0.0f32; n + 1];
    for y in 0..ny {
        f[..nx].copy_from_slice(&grid[y * nx..(y + 1) * nx]);
        envelope(&f[..nx], &mut d[..nx], &mut v, &mut z);
        grid[y * nx..(y + 1) * nx].copy_from_slice(&d[..nx]);
    }
    for x in 0..nx {
        for y in 0..ny {
            f[y] = grid[y * nx + x];
        }
        envelope(&f[..ny], &mut d[..ny], &mut v, &mut z);
        for y in 0..ny {
            grid[y * nx + x] = d[y];
        }
    }
    grid
}

/// One-dimensional transform: `d[q] = min_p (q − p)² + f[p]`.
fn envelope(f: &[f32], d: &mut [f32], v: &mut [usize], z: &mut [f32]) {
    let n = f.len();
    let Some(first) = f.iter().position(|x| x.is_finite()) else {
        d.fill(f32::INFINITY);
        return;
    };
    let mut k = 0;
    v[0] = first;
    z[0] = f32::NEG_INFINITY;
    z[1] = f32::INFINITY;
    for q in first + 1..n {
        if !f[q].is_finite() {
            continue;
        }
        let intersect = |p: usize| {
            let (qf, pf) = (q as f32, p as f32);
            ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf))
        };
        let mut s = intersect(v[k]);
        while s <= z[k] {
            k -= 1;
            s = intersect(v[k]);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f32::INFINITY;
    }
    k = 0;
    for (q, out) in d.iter_mut().enumerate() {
        while z[k + 1] < q as f32 {
            k += 1;
        }
        let dq = q as f32 - v[k] as f32;
        *out = dq * dq + f[v[k]];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force() {
        let (nx, ny) = (13, 9);
        let occupied: Vec<bool> = (0..nx * ny).map(|i| i % 17 == 3 || i == 50).collect();
        let d = squared_edt(&occupied, nx, ny);
        for y in 0..ny {
            for x in 0..nx {
                let best = (0..nx * ny)
                    .filter(|&j| occupied[j])
                    .map(|j| {
                        let (ox, oy) = ((j % nx) as f32, (j / nx) as f32);
                        (x as f32 - ox).powi(2) + (y as f32 - oy).powi(2)
                    })
                    .fold(f32::INFINITY, f32::min);
                assert_eq!(d[y * nx + x], best, "cell ({x}, {y})");
            }
        }
    }

    #[test]
    fn empty_grid_is_infinitely_far() {
        assert!(squared_edt(&[false; 12], 4, 3)
            .iter()
            .all(|d| d.is_infinite()));
    }
}
