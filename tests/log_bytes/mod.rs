//! Byte surgery on record logs for the tests that alter one (the layout of
//! runtime/src/record/mod.rs): where tick k's command payload is, and how
//! to refresh a record's CRC and the trailer's digest so that only replay
//! can see the change.
#![allow(dead_code)]

/// Byte offset of tick `k`'s command payload (header, then 4 records per tick).
pub fn command_payload_offset(bytes: &[u8], k: usize) -> usize {
    let header_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let mut off = 16 + header_len + 4;
    let mut index = 0;
    loop {
        let len = u32::from_le_bytes(bytes[off + 9..off + 13].try_into().unwrap()) as usize;
        if index == 4 * k + 2 {
            return off + 13;
        }
        off += 13 + len + 4;
        index += 1;
    }
}

/// Recompute the CRC of the record whose payload starts at `payload_at`,
/// and the trailer's SHA-256 of the records (and its CRC): a change the
/// log's checks cannot see, for replay to find.
pub fn refresh_crc(bytes: &mut [u8], payload_at: usize) {
    let crc_of = |bytes: &mut [u8], start: usize| {
        let len = u32::from_le_bytes(bytes[start + 9..start + 13].try_into().unwrap()) as usize;
        let crc = crc32fast::hash(&bytes[start..start + 13 + len]);
        bytes[start + 13 + len..start + 17 + len].copy_from_slice(&crc.to_le_bytes());
    };
    crc_of(bytes, payload_at - 13);
    // The trailer: the last 73 bytes (13 frame head, 56 payload, 4 CRC);
    // its digest sits after the tick and record counts.
    let (records, trailer) = (16 + u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize + 4, bytes.len() - 73);
    let digest = <sha2::Sha256 as sha2::Digest>::digest(&bytes[records..trailer]);
    bytes[trailer + 13 + 16..trailer + 13 + 48].copy_from_slice(&digest);
    crc_of(bytes, trailer);
}

/// `bytes` with its header's JSON changed by `edit` (length and checksum
/// rewritten, the records untouched).
pub fn rewrite_header(bytes: &[u8], edit: impl Fn(&mut serde_json::Value)) -> Vec<u8> {
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let mut header: serde_json::Value = serde_json::from_slice(&bytes[16..16 + len]).unwrap();
    edit(&mut header);
    let json = serde_json::to_vec(&header).unwrap();
    let mut out = bytes[..12].to_vec();
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(&json);
    out.extend_from_slice(&crc32fast::hash(&json).to_le_bytes());
    out.extend_from_slice(&bytes[16 + len + 4..]);
    out
}
