//! The wire layout of every message, as a table built from the Rust types
//! themselves (`offset_of!`, `size_of`, `align_of`, each field's type
//! checked by the compiler), and a layout hash computed from it at compile
//! time. An external node (another language, another build) computes the
//! same hash from its own mirror of the struct and sends it in its
//! [`crate::Hello`]; a reordered or retyped field changes the hash even when
//! the size and the type name still match, so the scheduler refuses it
//! instead of misreading it.
//!
//! The hash is FNV-1a 64 over, in order: the type name's bytes and a 0
//! byte, the size and the alignment (u64 little-endian each), then per
//! field its name's bytes and a 0 byte, its offset (u64 LE), its element
//! type's code ([`WireType::code`], one byte) and its element count (u64 LE).
//!
//! ```
//! use finepoint_msgs::{Command, WireLayout};
//! assert_eq!(Command::SIZE, std::mem::size_of::<Command>());
//! assert_eq!(Command::WIRE_FIELDS[0].name, "tick");
//! assert_ne!(Command::LAYOUT_HASH, finepoint_msgs::Estimate::LAYOUT_HASH);
//! ```

/// The element type of a wire field (native endianness).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WireType {
    /// Unsigned 8-bit integer (bytes of a text field).
    U8,
    /// Unsigned 32-bit integer.
    U32,
    /// Unsigned 64-bit integer.
    U64,
    /// IEEE 754 binary64.
    F64,
}

impl WireType {
    /// The code of this type in the layout hash (any other type, e.g. a
    /// 32-bit float, must hash with a code not listed here).
    pub const fn code(self) -> u8 {
        match self {
            WireType::U8 => 1,
            WireType::U32 => 2,
            WireType::U64 => 3,
            WireType::F64 => 4,
        }
    }

    /// Bytes per element.
    pub const fn size(self) -> usize {
        match self {
            WireType::U8 => 1,
            WireType::U32 => 4,
            WireType::U64 | WireType::F64 => 8,
        }
    }

    /// The C name of the type (as in `<stdint.h>`).
    pub const fn c_name(self) -> &'static str {
        match self {
            WireType::U8 => "uint8_t",
            WireType::U32 => "uint32_t",
            WireType::U64 => "uint64_t",
            WireType::F64 => "double",
        }
    }
}

/// A Rust field type that may appear on the wire: a scalar or an array of one.
pub trait WireScalar {
    /// The element type.
    const TYPE: WireType;
    /// Elements (1 for a scalar).
    const COUNT: usize;
}

macro_rules! scalar {
    ($t:ty, $w:ident) => {
        impl WireScalar for $t {
            const TYPE: WireType = WireType::$w;
            const COUNT: usize = 1;
        }
    };
}
scalar!(u8, U8);
scalar!(u32, U32);
scalar!(u64, U64);
scalar!(f64, F64);

impl<T: WireScalar, const N: usize> WireScalar for [T; N] {
    const TYPE: WireType = T::TYPE;
    const COUNT: usize = N * T::COUNT;
}

/// One field of a message on the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WireField {
    /// Field name as in the struct.
    pub name: &'static str,
    /// Byte offset from the start of the message.
    pub offset: usize,
    /// Element type.
    pub ty: WireType,
    /// Elements (1 for a scalar).
    pub count: usize,
    /// Unit of each element ("-" for none).
    pub unit: &'static str,
    /// What it means, in a few words.
    pub meaning: &'static str,
}

impl WireField {
    /// Bytes the field takes.
    pub const fn size(&self) -> usize {
        self.ty.size() * self.count
    }
}

/// The wire layout of a message type.
pub trait WireLayout: Sized {
    /// The iceoryx2 type name (the `#[type_name]` of the struct).
    const TYPE_NAME: &'static str;
    /// Every field, in memory order.
    const WIRE_FIELDS: &'static [WireField];
    /// `size_of::<Self>()`.
    const SIZE: usize = core::mem::size_of::<Self>();
    /// `align_of::<Self>()`.
    const ALIGN: usize = core::mem::align_of::<Self>();
    /// The layout hash (see the module documentation).
    const LAYOUT_HASH: u64 = layout_hash(Self::TYPE_NAME, Self::SIZE, Self::ALIGN, Self::WIRE_FIELDS);
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

const fn fnv_bytes(mut h: u64, bytes: &[u8]) -> u64 {
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(FNV_PRIME);
        i += 1;
    }
    h
}

const fn fnv_u64(h: u64, v: u64) -> u64 {
    fnv_bytes(h, &v.to_le_bytes())
}

/// The layout hash of a type name, size, alignment and field table.
pub const fn layout_hash(type_name: &str, size: usize, align: usize, fields: &[WireField]) -> u64 {
    let mut h = fnv_bytes(FNV_OFFSET, type_name.as_bytes());
    h = fnv_bytes(h, &[0]);
    h = fnv_u64(h, size as u64);
    h = fnv_u64(h, align as u64);
    let mut i = 0;
    while i < fields.len() {
        let f = &fields[i];
        h = fnv_bytes(h, f.name.as_bytes());
        h = fnv_bytes(h, &[0]);
        h = fnv_u64(h, f.offset as u64);
        h = fnv_bytes(h, &[f.ty.code()]);
        h = fnv_u64(h, f.count as u64);
        i += 1;
    }
    h
}

/// `wire_layout!(Type, "type name", { field: RustType, "unit", "meaning"; … })`:
/// the [`WireLayout`] of `Type`, each field's offset from `offset_of!` and
/// its element type from its declared Rust type, which the compiler checks
/// against the struct.
macro_rules! wire_layout {
    ($t:ty, $name:literal, { $($f:ident : $ft:ty, $unit:literal, $meaning:literal;)* }) => {
        impl $crate::layout::WireLayout for $t {
            const TYPE_NAME: &'static str = $name;
            const WIRE_FIELDS: &'static [$crate::layout::WireField] = &[$(
                $crate::layout::WireField {
                    name: stringify!($f),
                    offset: core::mem::offset_of!($t, $f),
                    ty: <$ft as $crate::layout::WireScalar>::TYPE,
                    count: <$ft as $crate::layout::WireScalar>::COUNT,
                    unit: $unit,
                    meaning: $meaning,
                },
            )*];
        }
        const _: () = {
            // The declared type of every field is the struct's own.
            #[allow(dead_code)]
            fn check(m: &$t) { $( let _: &$ft = &m.$f; )* }
        };
    };
}
pub(crate) use wire_layout;
