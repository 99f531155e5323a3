//! Shared by the fuzz targets: a reader that turns the fuzzer's bytes into sizes,
//! parameters and inputs, biased towards the values that break numerical code.
#![allow(dead_code)] // each target uses a different part

/// Values worth trying wherever an `f32` goes (zero signs, limits, subnormals, NaN).
pub const SPECIAL: [f32; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    2.0,
    1e-45,
    f32::MIN_POSITIVE,
    1e-30,
    1e6,
    1e20,
    1e30,
    f32::MAX,
    -f32::MAX,
    f32::INFINITY,
    f32::NAN,
];

/// Reads the fuzzer's bytes front to back; past the end every read gives 0.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }

    pub fn is_empty(&self) -> bool {
        self.pos >= self.data.len()
    }

    pub fn rest(&self) -> &'a [u8] {
        &self.data[self.pos.min(self.data.len())..]
    }

    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }

    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    pub fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }

    /// A uniform in [0, 1] from 16 bits.
    pub fn unit(&mut self) -> f32 {
        f32::from(self.u16()) / 65535.0
    }

    /// A configuration parameter: mostly `default`, else a scaled default, a value in
    /// [0, 1] or [0, 4], a special value, or raw bits.
    pub fn param(&mut self, default: f32) -> f32 {
        match self.u8() % 8 {
            0..=2 => default,
            3 => self.unit(),
            4 => default * f32::from(self.u8()) / 16.0,
            5 => SPECIAL[usize::from(self.u8() % 16)],
            6 => 4.0 * self.unit(),
            _ => f32::from_bits(self.u32()),
        }
    }

    /// An input element: mostly a sensor-like value in [0, 1], sometimes 0/1 (a
    /// bumper), a special value, a huge finite value or raw bits.
    pub fn input(&mut self) -> f32 {
        match self.u8() % 8 {
            0..=3 => self.unit(),
            4 => f32::from(self.u8() & 1),
            5 => SPECIAL[usize::from(self.u8() % 16)],
            6 => self.unit() * 1e6,
            _ => f32::from_bits(self.u32()),
        }
    }

    /// A reward: `None`, a policy-like value, a special value or raw bits.
    pub fn reward(&mut self) -> Option<f32> {
        match self.u8() % 8 {
            0 => None,
            1..=4 => Some([-1.0, 0.8, -0.4, 0.3, 0.1, -0.8, 0.0, 1.0][usize::from(self.u8() % 8)]),
            5 => Some(SPECIAL[usize::from(self.u8() % 16)]),
            6 => Some(2.0 * self.unit() - 1.0),
            _ => Some(f32::from_bits(self.u32())),
        }
    }
}

/// Whether `RRL_FUZZ_KNOWN_OVERFLOW` is set: then a state that turned non-finite
/// after an `Ok` step (the known, reported overflow bug: the step checks `z`,
/// `prediction` and `r_internal` but not what its updates write) ends the input
/// quietly instead of crashing, so that a campaign can look for other bugs.
pub fn tolerate_known_overflow() -> bool {
    static FLAG: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *FLAG.get_or_init(|| std::env::var_os("RRL_FUZZ_KNOWN_OVERFLOW").is_some())
}

/// The known overflows: a state key that became NaN or infinite (bug 1), or, after a
/// step whose R' was huge (|R'| >= 1e6, far outside anything a teacher in [-1, 1]
/// produces at sensor-range inputs), a column of W or row of W' that no longer sums
/// to 1 because its sum overflowed to +inf before eq. 12 (bug 2).
pub fn is_known_overflow(e: &rrl_core::Error, r_internal: f32) -> bool {
    match e {
        rrl_core::Error::InvalidState { problem, .. } => {
            *problem == "contains NaN or infinity"
                || *problem == "NaN or infinite"
                || (r_internal.abs() >= 1e6
                    && (*problem == "a column does not sum to 1 (eq. 8)"
                        || *problem == "a row does not sum to 1 (eq. 9)"))
        }
        _ => false,
    }
}
