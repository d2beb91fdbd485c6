//! The job graph: a DAG over the checked bindings, in dependency levels.
//!
//! Edges come from [`BindingInfo::deps`](crate::check::BindingInfo::deps). A binding's level
//! is one more than the highest level of its dependencies (0 without any), so every binding of
//! a level depends only on earlier levels and the bindings of one level can run in parallel
//! (Kahn's topological sort, grouped by longest-path depth). The checker only lets a binding
//! refer to bindings above it, so the graph is acyclic by construction; a dependency that is
//! not a binding (reported by the checker) is ignored here.

use std::collections::HashMap;

use crate::check::Program;

/// The graph of a program, as indices into `Program::bindings`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Graph {
    /// `deps[i]`: the bindings binding `i` uses.
    pub deps: Vec<Vec<usize>>,
    /// Bindings grouped by level; each level in source order.
    pub levels: Vec<Vec<usize>>,
}

impl Graph {
    /// Builds the graph of `program`.
    pub fn new(program: &Program) -> Graph {
        let index: HashMap<&str, usize> =
            program.bindings.iter().enumerate().map(|(i, b)| (b.name.name.as_str(), i)).collect();
        let deps: Vec<Vec<usize>> = program
            .bindings
            .iter()
            .enumerate()
            .map(|(i, b)| {
                b.deps
                    .iter()
                    .filter_map(|d| index.get(d.as_str()).copied())
                    .filter(|&j| j != i)
                    .collect()
            })
            .collect();
        // Kahn's algorithm: repeatedly take the bindings whose dependencies are all placed.
        let n = deps.len();
        let mut level = vec![usize::MAX; n];
        let mut remaining: Vec<usize> = deps.iter().map(Vec::len).collect();
        let mut users: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (i, ds) in deps.iter().enumerate() {
            for &d in ds {
                users[d].push(i);
            }
        }
        let mut frontier: Vec<usize> = (0..n).filter(|&i| remaining[i] == 0).collect();
        let mut levels = Vec::new();
        let mut depth = 0;
        while !frontier.is_empty() {
            frontier.sort_unstable();
            let mut next = Vec::new();
            for &i in &frontier {
                level[i] = depth;
                for &u in &users[i] {
                    remaining[u] -= 1;
                    if remaining[u] == 0 {
                        next.push(u);
                    }
                }
            }
            levels.push(std::mem::take(&mut frontier));
            frontier = next;
            depth += 1;
        }
        // A cycle cannot pass the checker; should one appear, its bindings run last, in order,
        // and fail on their missing values instead of being dropped.
        let stuck: Vec<usize> = (0..n).filter(|&i| level[i] == usize::MAX).collect();
        if !stuck.is_empty() {
            levels.push(stuck);
        }
        Graph { deps, levels }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_respect_dependencies() {
        let a = crate::analyze(
            "let A = [0 1; -1 -2]\nlet B = [0; 1]\nlet G = ss(A, B, [1 0], 0)\nlet n = hinfnorm(G)\nlet h = h2norm(G)\nlet r = care(A, B, eye(2), 1)\n",
        );
        let g = Graph::new(&a.program);
        assert_eq!(g.levels, vec![vec![0, 1], vec![2, 5], vec![3, 4]]);
        assert_eq!(g.deps[2], vec![0, 1]);
        // Every dependency sits in an earlier level.
        let level_of = |i: usize| g.levels.iter().position(|l| l.contains(&i)).unwrap();
        for (i, ds) in g.deps.iter().enumerate() {
            for &d in ds {
                assert!(level_of(d) < level_of(i));
            }
        }
    }
}
