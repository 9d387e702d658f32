//! `rate_fields!`: from the one list of the pair loop's rate fields (in `forces/terms.rs`), the
//! four things made of it — a particle's `Rates`, the arrays taken out of the
//! particles while the loop runs, one task's slices of them, and the store of a particle's
//! rates into its task's slices.

/// Each entry is `name: Type = start, in |p| where`: the field's type, its value before a's
/// pairs, and the array it is stored into, `Some(&mut …)` of `p: &mut Particles<D>` or `None`
/// when the case lacks it (a term that is off). An array that is empty is not written.
macro_rules! rate_fields {
    ($( $(#[$doc:meta])* $name:ident : $ty:ty = $start:expr, in |$p:ident| $place:expr; )*) => {
        /// Rates of one fluid particle.
        #[derive(Debug, Clone, Copy)]
        pub(super) struct Rates<const D: usize> {
            $( $(#[$doc])* pub(super) $name: $ty, )*
        }

        impl<const D: usize> Rates<D> {
            /// The rates before a particle's pairs.
            #[inline(always)]
            pub(super) fn start() -> Self {
                Rates { $( $name: $start, )* }
            }
        }

        /// The arrays the pair loop writes, out of the particles while it runs (empty when a
        /// case lacks them).
        pub(super) struct RateArrays<const D: usize> {
            $( $name: Vec<$ty>, )*
        }

        /// The rates of fluid particles `start..start + len`, written by one task.
        pub(super) struct RateRun<'a, const D: usize> {
            pub(super) start: usize,
            pub(super) len: usize,
            $( $name: &'a mut [$ty], )*
        }

        impl<const D: usize> RateArrays<D> {
            pub(super) fn take(p: &mut Particles<D>) -> Self {
                RateArrays {
                    $( $name: {
                        #[allow(unused_variables)]
                        let $p = &mut *p;
                        let place: Option<&mut Vec<$ty>> = $place;
                        place.map(std::mem::take).unwrap_or_default()
                    }, )*
                }
            }

            pub(super) fn restore(self, p: &mut Particles<D>) {
                $( {
                    #[allow(unused_variables)]
                    let $p = &mut *p;
                    let place: Option<&mut Vec<$ty>> = $place;
                    if let Some(place) = place {
                        *place = self.$name;
                    }
                } )*
            }

            /// The arrays of `n` fluid particles cut into runs of `len`.
            pub(super) fn runs(&mut self, n: usize, len: usize) -> Vec<RateRun<'_, D>> {
                let count = n.div_ceil(len);
                $( let mut $name = cut(&mut self.$name, len, count).into_iter(); )*
                (0..count)
                    .map(|k| RateRun {
                        start: k * len,
                        len: len.min(n - k * len),
                        $( $name: $name.next().unwrap_or_default(), )*
                    })
                    .collect()
            }
        }

        impl<const D: usize> RateRun<'_, D> {
            #[inline(always)]
            pub(super) fn store(&mut self, k: usize, r: Rates<D>) {
                $( if !self.$name.is_empty() {
                    self.$name[k] = r.$name;
                } )*
            }
        }
    };
}

pub(super) use rate_fields;
