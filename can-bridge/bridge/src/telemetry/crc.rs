//! CRC-32 as in IEEE 802.3 / zlib / PNG: reflected polynomial 0xEDB88320, initial value and final
//! XOR 0xFFFFFFFF; check value `crc32(b"123456789") = 0xCBF43926` (Williams, "A painless guide to CRC
//! error detection algorithms", 1993, the CRC-32 entry of its catalogue). Table-driven, one byte per
//! step; the table is built at compile time.

const fn table() -> [u32; 256] {
    let mut t = [0u32; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            k += 1;
        }
        t[i] = c;
        i += 1;
    }
    t
}

static TABLE: [u32; 256] = table();

/// CRC-32 of `data`. Real-time: allocation-free.
#[must_use]
pub fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in data {
        c = TABLE[((c ^ u32::from(b)) & 0xFF) as usize] ^ (c >> 8);
    }
    c ^ 0xFFFF_FFFF
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_value_and_single_bit_flips() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
        // a CRC detects every single-bit error
        let data = *b"rmc cycle log frame";
        let c = crc32(&data);
        for i in 0..data.len() * 8 {
            let mut d = data;
            d[i / 8] ^= 1 << (i % 8);
            assert_ne!(crc32(&d), c, "bit {i}");
        }
    }
}
