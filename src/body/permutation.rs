//! Renumbering the bodies and spheres of a run: a permutation is the list `from` of old
//! indices, new index `k` taking what was at `from[k]`.

/// `items` in a new order: entry `k` is `items[from[k]]`.
pub fn gathered<T: Copy>(items: &[T], from: &[u32]) -> Vec<T> {
    from.iter().map(|&i| items[i as usize]).collect()
}

/// The inverse of permutation `from`: the new index of each old one.
pub fn inverse(from: &[u32]) -> Vec<u32> {
    let mut to = vec![0; from.len()];
    for (k, &i) in from.iter().enumerate() {
        to[i as usize] = k as u32;
    }
    to
}

/// True when `from` leaves every index in place.
pub fn is_identity(from: &[u32]) -> bool {
    from.iter().enumerate().all(|(k, &i)| i as usize == k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gathering_by_a_permutation_and_its_inverse_gives_the_items_back() {
        let items = ['a', 'b', 'c', 'd'];
        let from = [2, 0, 3, 1];
        let moved = gathered(&items, &from);
        assert_eq!(moved, ['c', 'a', 'd', 'b']);
        assert_eq!(gathered(&moved, &inverse(&from)), items);
        assert!(!is_identity(&from));
        assert!(is_identity(&[0, 1, 2]));
    }
}
