//! The byte encoding of a run's snapshot ([`crate::simulation::Simulation::snapshot`]): a run
//! brought to a time in one place (the page's compute worker) goes on in another (the page) as
//! if it had never left, bit for bit.
//!
//! Plain little-endian bytes, written by hand rather than derived: every `f64` as its 64 bits
//! (`to_bits`, so −0, subnormals and NaN payloads survive, which no decimal text guarantees), a
//! length before every list, a tag before every variant. The page that reads it is size-bound,
//! and a derived format's visitors cost it several times this reader.

use nalgebra::SMatrix;

/// Why a snapshot cannot be restored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the snapshot cannot be restored: {0}")]
pub struct SnapshotError(pub String);

/// The bytes being written.
#[derive(Debug, Default)]
pub struct Writer {
    /// What is written so far.
    pub bytes: Vec<u8>,
}

/// The bytes being read, and where.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Writer {
    /// One byte.
    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }

    /// A flag as one byte.
    pub fn bool(&mut self, v: bool) {
        self.u8(u8::from(v));
    }

    /// Eight bytes, little-endian.
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A count or an index.
    pub fn usize(&mut self, v: usize) {
        self.u64(v as u64);
    }

    /// A number as its 64 bits.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    /// Numbers as their bits, without a length (the reader knows it).
    pub fn f64s(&mut self, v: &[f64]) {
        for x in v {
            self.f64(*x);
        }
    }

    /// A text: its length in bytes, then its UTF-8.
    pub fn str(&mut self, v: &str) {
        self.usize(v.len());
        self.bytes.extend_from_slice(v.as_bytes());
    }
}

impl<'a> Reader<'a> {
    /// Reads `bytes` from the start.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], SnapshotError> {
        let end = self.at.checked_add(n).filter(|e| *e <= self.bytes.len());
        let Some(end) = end else {
            return Err(SnapshotError(format!(
                "it ends at byte {} of {}, in the middle of a value (a truncated or foreign snapshot)",
                self.bytes.len(),
                self.at + n
            )));
        };
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    /// One byte.
    pub fn u8(&mut self) -> Result<u8, SnapshotError> {
        Ok(self.take(1)?[0])
    }

    /// A flag (0 or 1).
    pub fn bool(&mut self) -> Result<bool, SnapshotError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(SnapshotError(format!("byte {} is {b}, not a flag (0 or 1)", self.at - 1))),
        }
    }

    /// Eight bytes, little-endian.
    pub fn u64(&mut self) -> Result<u64, SnapshotError> {
        let mut b = [0u8; 8];
        b.copy_from_slice(self.take(8)?);
        Ok(u64::from_le_bytes(b))
    }

    /// A count or an index, at most `max` (what the configuration allows, so that a foreign
    /// snapshot cannot ask for the memory of a huge list).
    pub fn usize_at_most(&mut self, max: usize, what: &str) -> Result<usize, SnapshotError> {
        let v = self.u64()?;
        usize::try_from(v).ok().filter(|v| *v <= max).ok_or_else(|| {
            SnapshotError(format!("{what} is {v}, more than the {max} this configuration allows"))
        })
    }

    /// A number from its 64 bits.
    pub fn f64(&mut self) -> Result<f64, SnapshotError> {
        Ok(f64::from_bits(self.u64()?))
    }

    /// Numbers into `out`.
    pub fn f64s(&mut self, out: &mut [f64]) -> Result<(), SnapshotError> {
        for x in out {
            *x = self.f64()?;
        }
        Ok(())
    }

    /// A text of at most `max` bytes.
    pub fn str(&mut self, max: usize, what: &str) -> Result<&'a str, SnapshotError> {
        let n = self.usize_at_most(max, what)?;
        std::str::from_utf8(self.take(n)?).map_err(|_| SnapshotError(format!("{what} is not UTF-8")))
    }

    /// Every byte was read: a longer snapshot is of another layout.
    pub fn finish(&self) -> Result<(), SnapshotError> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(SnapshotError(format!(
                "{} bytes follow its end at byte {} (a snapshot of another version)",
                self.bytes.len() - self.at,
                self.at
            )))
        }
    }
}

/// A value the snapshot holds as a fixed number of plain values.
pub trait Field: Sized {
    /// Writes it.
    fn put(&self, w: &mut Writer);
    /// Reads it back.
    fn read(r: &mut Reader<'_>) -> Result<Self, SnapshotError>;
}

impl Field for f64 {
    fn put(&self, w: &mut Writer) {
        w.f64(*self);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, SnapshotError> {
        r.f64()
    }
}

impl Field for u64 {
    fn put(&self, w: &mut Writer) {
        w.u64(*self);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, SnapshotError> {
        r.u64()
    }
}

impl Field for bool {
    fn put(&self, w: &mut Writer) {
        w.bool(*self);
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, SnapshotError> {
        r.bool()
    }
}

impl<const R: usize, const C: usize> Field for SMatrix<f64, R, C> {
    fn put(&self, w: &mut Writer) {
        w.f64s(self.as_slice());
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, SnapshotError> {
        let mut m = Self::zeros();
        r.f64s(m.as_mut_slice())?;
        Ok(m)
    }
}

impl<T: Field + Copy + Default, const N: usize> Field for [T; N] {
    fn put(&self, w: &mut Writer) {
        for x in self {
            x.put(w);
        }
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, SnapshotError> {
        let mut out = [T::default(); N];
        for x in &mut out {
            *x = T::read(r)?;
        }
        Ok(out)
    }
}

impl<T: Field> Field for Option<T> {
    fn put(&self, w: &mut Writer) {
        w.bool(self.is_some());
        if let Some(v) = self {
            v.put(w);
        }
    }
    fn read(r: &mut Reader<'_>) -> Result<Self, SnapshotError> {
        if r.bool()? { T::read(r).map(Some) } else { Ok(None) }
    }
}

/// The FNV-1a 64 digest of a snapshot's bytes, as 16 hex digits: two runs with one digest are
/// the same run, bit for bit (for the browser suite, which compares runs made in two ways).
pub fn digest(bytes: &[u8]) -> String {
    let h = bytes
        .iter()
        .fold(0xCBF2_9CE4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01B3));
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_their_bits_and_a_short_or_long_snapshot_is_refused() {
        let odd = [-0.0, f64::MIN_POSITIVE / 3.0, f64::from_bits(0x7FF8_0000_0000_0ABC), 0.1 + 0.2, f64::MAX];
        let mut w = Writer::default();
        w.f64s(&odd);
        w.str("wave.noise");
        Some(nalgebra::Vector3::new(1.0, -2.0, 3.5)).put(&mut w);
        let mut r = Reader::new(&w.bytes);
        let mut back = [0.0; 5];
        r.f64s(&mut back).expect("numbers");
        assert_eq!(back.map(f64::to_bits), odd.map(f64::to_bits));
        assert_eq!(r.str(64, "a key").expect("text"), "wave.noise");
        assert_eq!(
            <Option<nalgebra::Vector3<f64>>>::read(&mut r).expect("a vector"),
            Some([1.0, -2.0, 3.5].into())
        );
        r.finish().expect("all read");
        let e = Reader::new(&w.bytes[..w.bytes.len() - 1]).f64s(&mut [0.0; 11]).expect_err("short");
        assert!(e.to_string().contains("truncated"), "{e}");
        let mut long = w.bytes.clone();
        long.push(0);
        let mut r = Reader::new(&long);
        r.take(w.bytes.len()).expect("the snapshot");
        assert!(r.finish().expect_err("long").to_string().contains("1 bytes follow"));
    }
}
