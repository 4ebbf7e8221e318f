//! A 128-bit floating-point number (astro-float) with the few operations the reference needs.

use astro_float::{BigFloat, Consts, RoundingMode};
use std::cell::RefCell;
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Mantissa bits: about 38 decimal digits.
const BITS: usize = 128;
const ROUND: RoundingMode = RoundingMode::ToEven;

thread_local! {
    static CONSTS: RefCell<Consts> = RefCell::new(Consts::new().expect("astro-float constants"));
}

/// A number carried to [`BITS`] bits.
#[derive(Clone, Debug)]
pub struct Hp(BigFloat);

impl Hp {
    pub fn new(x: f64) -> Hp {
        Hp(BigFloat::from_f64(x, BITS))
    }

    pub fn to_f64(&self) -> f64 {
        self.0.to_string().parse().expect("a decimal number")
    }

    fn with_consts(&self, f: impl FnOnce(&BigFloat, &mut Consts) -> BigFloat) -> Hp {
        CONSTS.with(|cc| Hp(f(&self.0, &mut cc.borrow_mut())))
    }

    pub fn sin(&self) -> Hp {
        self.with_consts(|x, cc| x.sin(BITS, ROUND, cc))
    }

    pub fn cos(&self) -> Hp {
        self.with_consts(|x, cc| x.cos(BITS, ROUND, cc))
    }

    pub fn sqrt(&self) -> Hp {
        Hp(self.0.sqrt(BITS, ROUND))
    }

    pub fn exp(&self) -> Hp {
        self.with_consts(|x, cc| x.exp(BITS, ROUND, cc))
    }

    pub fn ln(&self) -> Hp {
        self.with_consts(|x, cc| x.ln(BITS, ROUND, cc))
    }

    pub fn pi() -> Hp {
        CONSTS.with(|cc| Hp(cc.borrow_mut().pi(BITS, ROUND)))
    }

    pub fn is_negative(&self) -> bool {
        self.0.is_negative() && !self.0.is_zero()
    }

    /// The angle of (x, y) in (−π, π].
    pub fn atan2(y: &Hp, x: &Hp) -> Hp {
        if x.0.is_zero() {
            let half = Hp::pi() * Hp::new(0.5);
            return if y.is_negative() { -half } else { half };
        }
        let base = (y / x).with_consts(|q, cc| q.atan(BITS, ROUND, cc));
        if !x.is_negative() {
            base
        } else if y.is_negative() {
            base - Hp::pi()
        } else {
            base + Hp::pi()
        }
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident) => {
        impl $trait<&Hp> for &Hp {
            type Output = Hp;
            fn $method(self, other: &Hp) -> Hp {
                Hp(self.0.$method(&other.0, BITS, ROUND))
            }
        }
        impl $trait<Hp> for Hp {
            type Output = Hp;
            fn $method(self, other: Hp) -> Hp {
                Hp(self.0.$method(&other.0, BITS, ROUND))
            }
        }
    };
}
binary!(Add, add);
binary!(Sub, sub);
binary!(Mul, mul);
binary!(Div, div);

impl Neg for Hp {
    type Output = Hp;
    fn neg(self) -> Hp {
        Hp(self.0.neg())
    }
}

impl PartialEq for Hp {
    fn eq(&self, other: &Hp) -> bool {
        self.partial_cmp(other) == Some(Ordering::Equal)
    }
}

impl PartialOrd for Hp {
    fn partial_cmp(&self, other: &Hp) -> Option<Ordering> {
        self.0.cmp(&other.0).map(|c| c.cmp(&0))
    }
}
