//! A checkpoint on disk: a frame of magic, payload length and CRC-32 around the payload, so
//! a file cut short or damaged is recognised; two slots written in turn, each atomically
//! ([`crate::output::write_atomically`]: temporary file, fsync, rename, fsync of the folder),
//! so one whole checkpoint survives a kill at any moment.

use std::path::{Path, PathBuf};

/// The first bytes of a checkpoint file (format version 2: the state keeps the
/// simulation's numbering of the bodies; 3: the bodies keep their inverse mass and rotation
/// constants; 4: the energy ledger's losses no longer carry the elastic energy, which is
/// computed when sampled; 5: a body's rotation constants say whether its orientation turns,
/// `simulation.sphere_orientation`; 6: a candidate pair keeps only the coefficients its
/// sizes and masses set, K_n and the dashpot).
const MAGIC: &[u8; 8] = b"SFCKPT06";

/// The two slots of a run's folder, written in turn.
pub const SLOTS: [&str; 2] = ["checkpoint-a.bin", "checkpoint-b.bin"];

/// Wraps `payload` in the frame: magic, length (u64 LE), CRC-32 (u32 LE), payload.
pub fn frame(payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + 20);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

/// The payload of a framed file, or why the file is not a whole checkpoint.
pub fn unframe(bytes: &[u8]) -> Result<&[u8], String> {
    if bytes.len() >= 8 && bytes[..6] == MAGIC[..6] && bytes[..8] != MAGIC[..] {
        return Err(format!(
            "a checkpoint of format version {}, this slitflow reads version {}",
            String::from_utf8_lossy(&bytes[6..8]),
            String::from_utf8_lossy(&MAGIC[6..])
        ));
    }
    if bytes.len() < 20 || &bytes[..8] != MAGIC {
        return Err("not a slitflow checkpoint (bad magic)".into());
    }
    let len = u64::from_le_bytes(bytes[8..16].try_into().expect("8 bytes")) as usize;
    let crc = u32::from_le_bytes(bytes[16..20].try_into().expect("4 bytes"));
    let payload = &bytes[20..];
    if payload.len() != len {
        return Err(format!(
            "truncated: {} of {len} payload bytes",
            payload.len()
        ));
    }
    if crc32fast::hash(payload) != crc {
        return Err("checksum mismatch".into());
    }
    Ok(payload)
}

/// The slot files of `dir` that exist.
pub fn existing(dir: &Path) -> Vec<PathBuf> {
    SLOTS
        .iter()
        .map(|s| dir.join(s))
        .filter(|p| p.exists())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_gives_back_its_payload_and_refuses_damage() {
        let payload: Vec<u8> = (0..=255).collect();
        let framed = frame(&payload);
        assert_eq!(unframe(&framed).unwrap(), &payload[..]);
        let cut = &framed[..framed.len() - 1];
        assert!(unframe(cut).unwrap_err().contains("truncated"));
        let mut flipped = framed.clone();
        flipped[100] ^= 1;
        assert!(unframe(&flipped).unwrap_err().contains("checksum"));
        assert!(unframe(b"not a checkpoint at all").is_err());
    }
}
