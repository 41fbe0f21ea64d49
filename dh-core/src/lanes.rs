//! How the lane form of the emitted `f64` code groups joints into 4-lane registers, defined
//! once for the compiler (which builds one register per group) and the runtime (which loads
//! angles and stores Jacobian rows per group).
//!
//! A group is 4 consecutive joints. With `N >= 4` joints the groups start at 0, 4, 8, ... and
//! the last one ends at joint `N`, overlapping the one before it when 4 does not divide `N`
//! (7 joints: joints 0-3 and 3-6): every load and store is then a whole register inside its
//! array, with no masks or tails. With fewer than 4 joints there is one group, its lanes past
//! `N` padding.
//!
//! ```
//! use dh_core::lanes::{group_count, group_start};
//!
//! assert_eq!(group_count(7), 2);
//! assert_eq!([group_start(0, 7), group_start(1, 7)], [0, 3]);
//! assert_eq!((group_count(3), group_start(0, 3)), (1, 0));
//! assert_eq!((0..group_count(9)).map(|g| group_start(g, 9)).collect::<Vec<_>>(), [0, 4, 5]);
//! ```

/// Lanes of one register: `f64` in 256 bits.
pub const WIDTH: usize = 4;

/// How many groups `n` joints take: `ceil(n / 4)`, at least 1.
pub const fn group_count(n: usize) -> usize {
    if n <= WIDTH { 1 } else { n.div_ceil(WIDTH) }
}

/// The first joint of group `group` of `n` joints (lane `l` of the group holds joint
/// `group_start + l`).
pub const fn group_start(group: usize, n: usize) -> usize {
    if n <= WIDTH {
        0
    } else if group * WIDTH + WIDTH > n {
        n - WIDTH
    } else {
        group * WIDTH
    }
}
