//! Named blocks of a state vector: each component declares its states once ([`state_block!`]),
//! and a system lists its components in order ([`state_layout!`]); the offsets, the total
//! length, the state names and the absolute tolerances follow from those declarations.
//!
//! The integrator still sees one flat, fixed-size array; the blocks only give every component
//! typed access to its own part of it.

/// Declares a component's state block: a `Copy` struct of `f64` fields, each with its unit and
/// its absolute tolerance for adaptive integration (`f64::INFINITY` for a pure quadrature, such
/// as an energy integral, that takes no part in the step control). The same struct carries the
/// rates: field `x` of the rates is dx/dt.
#[macro_export]
macro_rules! state_block {
    (
        $(#[doc = $sdoc:literal])*
        pub struct $name:ident {
            $( $(#[doc = $fdoc:literal])* $field:ident [$unit:literal, $atol:expr] ),* $(,)?
        }
    ) => {
        $(#[doc = $sdoc])*
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        pub struct $name {
            $( $(#[doc = $fdoc])* #[doc = concat!("Unit: ", $unit, ".")] pub $field: f64, )*
        }

        impl $name {
            /// State names, in block order.
            pub const NAMES: &'static [&'static str] = &[$(stringify!($field)),*];
            /// Units, in block order.
            pub const UNITS: &'static [&'static str] = &[$($unit),*];
            /// Default absolute tolerances, in block order.
            pub const ATOL: &'static [f64] = &[$($atol),*];
            /// Number of states.
            pub const LEN: usize = Self::NAMES.len();

            /// The block from its slice of the state vector.
            #[inline]
            pub fn read(s: &[f64]) -> Self {
                match *s {
                    [$($field),*] => Self { $($field),* },
                    _ => panic!(concat!(stringify!($name), ": wrong block length")),
                }
            }

            /// Writes the block into its slice of the state vector.
            #[inline]
            pub fn write(&self, s: &mut [f64]) {
                s.copy_from_slice(&[$(self.$field),*]);
            }
        }
    };
}

/// Declares a system's state as the concatenation of component blocks, in order: adding a
/// component is one line here. Generates `LEN`, `read`, `write`, the block of each field
/// (`block_of`), the state names (`field.state`) and the default absolute tolerances.
#[macro_export]
macro_rules! state_layout {
    (
        $(#[doc = $sdoc:literal])*
        pub struct $name:ident {
            $( $(#[doc = $fdoc:literal])* $field:ident : $ty:ty ),* $(,)?
        }
    ) => {
        $(#[doc = $sdoc])*
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        pub struct $name {
            $( $(#[doc = $fdoc])* pub $field: $ty, )*
        }

        impl $name {
            const LENS: &'static [usize] = &[$(<$ty>::LEN),*];
            const FIELDS: &'static [&'static str] = &[$(stringify!($field)),*];
            /// Length of the whole state vector.
            pub const LEN: usize = {
                let mut n = 0;
                let mut k = 0;
                while k < Self::LENS.len() {
                    n += Self::LENS[k];
                    k += 1;
                }
                n
            };

            /// The typed state from the flat vector.
            #[inline]
            pub fn read(y: &[f64]) -> Self {
                let mut at = 0;
                $( let $field = {
                    let b = <$ty>::read(&y[at..at + <$ty>::LEN]);
                    at += <$ty>::LEN;
                    b
                }; )*
                let _ = at;
                Self { $($field),* }
            }

            /// Writes the typed state into the flat vector.
            #[inline]
            pub fn write(&self, y: &mut [f64]) {
                let mut at = 0;
                $(
                    self.$field.write(&mut y[at..at + <$ty>::LEN]);
                    at += <$ty>::LEN;
                )*
                let _ = at;
            }

            /// The block of component `field`.
            pub fn block_of(field: &str) -> Option<$crate::solver::block::Block> {
                let mut at = 0;
                for (f, n) in Self::FIELDS.iter().zip(Self::LENS) {
                    if *f == field {
                        return Some($crate::solver::block::Block { start: at, len: *n });
                    }
                    at += n;
                }
                None
            }

            /// Every state's name, `component.state`, in vector order.
            pub fn names() -> Vec<String> {
                let mut v = Vec::with_capacity(Self::LEN);
                $( v.extend(<$ty>::NAMES.iter().map(|n| format!("{}.{}", stringify!($field), n))); )*
                v
            }

            /// Every state's unit, in vector order.
            pub fn units() -> Vec<&'static str> {
                let mut v = Vec::with_capacity(Self::LEN);
                $( v.extend_from_slice(<$ty>::UNITS); )*
                v
            }

            /// The declared absolute tolerances, in vector order.
            pub fn default_tolerances() -> [f64; Self::LEN] {
                let mut a = [0.0; Self::LEN];
                let mut at = 0;
                $(
                    a[at..at + <$ty>::LEN].copy_from_slice(<$ty>::ATOL);
                    at += <$ty>::LEN;
                )*
                let _ = at;
                a
            }
        }
    };
}

/// A contiguous block of a state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Block {
    pub start: usize,
    pub len: usize,
}

impl Block {
    /// The index range of the block.
    pub fn range(&self) -> std::ops::Range<usize> {
        self.start..self.start + self.len
    }
}

#[cfg(test)]
mod tests {
    crate::state_block! {
        /// Two states.
        pub struct Pair {
            /// Position.
            x ["m", 1e-6],
            /// An integral.
            e ["J", f64::INFINITY],
        }
    }
    crate::state_block! {
        /// One state.
        pub struct Single {
            /// Speed.
            v ["m/s", 1e-3],
        }
    }
    crate::state_layout! {
        /// A system of two components.
        pub struct Both {
            a: Pair,
            b: Single,
            c: Pair,
        }
    }

    #[test]
    fn blocks_are_laid_out_in_order_and_round_trip() {
        assert_eq!(Both::LEN, 5);
        let y = [1.0, 2.0, 3.0, 4.0, 5.0];
        let s = Both::read(&y);
        assert_eq!((s.a.x, s.a.e, s.b.v, s.c.x, s.c.e), (1.0, 2.0, 3.0, 4.0, 5.0));
        let mut z = [0.0; 5];
        s.write(&mut z);
        assert_eq!(y, z);
        assert_eq!(Both::block_of("c").unwrap().range(), 3..5);
        assert_eq!(Both::block_of("d"), None);
        assert_eq!(Both::names(), ["a.x", "a.e", "b.v", "c.x", "c.e"]);
        assert_eq!(Both::units(), ["m", "J", "m/s", "m", "J"]);
        let t = Both::default_tolerances();
        assert_eq!(t[2], 1e-3);
        assert!(t[1].is_infinite() && t[4].is_infinite());
    }
}
