//! Generational handles of rod links, as rapier's `RigidBodyHandle`: an index into the
//! links' storage and a generation, so that the handle of a removed link never reaches the
//! link that later takes its slot.

/// Identifies a rod link in [`Rods`](super::Rods). A handle of a removed link stays invalid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RodHandle {
    index: u32,
    generation: u32,
}

impl RodHandle {
    /// A handle that never refers to a link.
    pub fn invalid() -> Self {
        Self {
            index: u32::MAX,
            generation: u32::MAX,
        }
    }

    /// The index and generation of the handle.
    pub fn into_raw_parts(self) -> (u32, u32) {
        (self.index, self.generation)
    }

    /// The handle of these raw parts.
    pub fn from_raw_parts(index: u32, generation: u32) -> Self {
        Self { index, generation }
    }
}

/// One slot of the storage: the generation of the link it holds or last held.
#[derive(Clone, Debug)]
struct Slot<T> {
    generation: u32,
    value: Option<T>,
}

/// Storage with generational handles; freed slots are reused with the next generation.
#[derive(Clone, Debug)]
pub(crate) struct Arena<T> {
    slots: Vec<Slot<T>>,
    free: Vec<u32>,
}

impl<T> Default for Arena<T> {
    fn default() -> Self {
        Self {
            slots: Vec::new(),
            free: Vec::new(),
        }
    }
}

impl<T> Arena<T> {
    /// Stores `value`, returning its handle.
    pub(crate) fn insert(&mut self, value: T) -> RodHandle {
        if let Some(index) = self.free.pop() {
            let slot = &mut self.slots[index as usize];
            slot.generation = slot.generation.wrapping_add(1);
            slot.value = Some(value);
            return RodHandle {
                index,
                generation: slot.generation,
            };
        }
        let index = u32::try_from(self.slots.len()).unwrap_or(u32::MAX);
        self.slots.push(Slot {
            generation: 0,
            value: Some(value),
        });
        RodHandle {
            index,
            generation: 0,
        }
    }

    /// Removes the value of `handle`, if it is still there.
    pub(crate) fn remove(&mut self, handle: RodHandle) -> Option<T> {
        let slot = self.slots.get_mut(handle.index as usize)?;
        if slot.generation != handle.generation {
            return None;
        }
        let value = slot.value.take()?;
        self.free.push(handle.index);
        Some(value)
    }

    pub(crate) fn get(&self, handle: RodHandle) -> Option<&T> {
        self.slots
            .get(handle.index as usize)
            .filter(|s| s.generation == handle.generation)
            .and_then(|s| s.value.as_ref())
    }

    pub(crate) fn get_mut(&mut self, handle: RodHandle) -> Option<&mut T> {
        self.slots
            .get_mut(handle.index as usize)
            .filter(|s| s.generation == handle.generation)
            .and_then(|s| s.value.as_mut())
    }

    /// Every stored value with its handle, in slot order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = (RodHandle, &T)> {
        self.slots.iter().enumerate().filter_map(|(i, s)| {
            s.value.as_ref().map(|v| {
                (
                    RodHandle {
                        index: i as u32,
                        generation: s.generation,
                    },
                    v,
                )
            })
        })
    }

    /// Every stored value, mutably, in slot order.
    pub(crate) fn values_mut(&mut self) -> impl Iterator<Item = &mut T> {
        self.slots.iter_mut().filter_map(|s| s.value.as_mut())
    }

    /// Every stored value, mutably, across rayon's threads.
    #[cfg(feature = "parallel")]
    pub(crate) fn slots_par_mut(&mut self) -> impl rayon::iter::ParallelIterator<Item = &mut T> + '_
    where
        T: Send,
    {
        use rayon::prelude::*;
        self.slots.par_iter_mut().filter_map(|s| s.value.as_mut())
    }

    /// Every stored value, in slot order.
    pub(crate) fn values(&self) -> impl Iterator<Item = &T> {
        self.slots.iter().filter_map(|s| s.value.as_ref())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_removed_handle_stays_invalid_when_its_slot_is_reused() {
        let mut a = Arena::default();
        let first = a.insert("first");
        assert_eq!(a.remove(first), Some("first"));
        let second = a.insert("second");
        assert_eq!(
            first.into_raw_parts().0,
            second.into_raw_parts().0,
            "the slot is reused"
        );
        assert_eq!(a.get(first), None, "the old handle reaches nothing");
        assert_eq!(a.get(second), Some(&"second"));
        assert_eq!(a.remove(first), None);
        assert_eq!(a.iter().count(), 1);
    }
}
