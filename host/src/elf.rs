//! The structural check of a plugin file's ELF image, on the bytes in memory, before the
//! dynamic loader sees them.
//!
//! The dynamic loader maps a file's `PT_LOAD` segments straight from the file; a segment
//! that reaches past the end of a truncated file is mapped anyway and the first touch of
//! the missing pages kills the process with `SIGBUS`. Every extent the loader or abi_stable
//! will read is therefore checked against the real length here: the file header, the
//! program-header table, each `PT_LOAD` segment's file extent, `PT_DYNAMIC` and, when
//! present, the section-header table and each section that occupies file space.
//!
//! The format is the System V gABI, ELF-64 little-endian (the only kind this host can load).

use std::fmt;

const EI_NIDENT: usize = 16;
const ELFCLASS64: u8 = 2;
const ELFDATA2LSB: u8 = 1;
const EV_CURRENT: u8 = 1;
const ET_DYN: u16 = 3;
const EHDR_SIZE: usize = 64;
const PHDR_SIZE: usize = 56;
const SHDR_SIZE: usize = 64;
const PT_LOAD: u32 = 1;
const PT_DYNAMIC: u32 = 2;
const SHT_NOBITS: u32 = 8;

/// The `e_machine` of the architecture this executive runs on.
pub const HOST_MACHINE: u16 = if cfg!(target_arch = "x86_64") {
    62 // EM_X86_64
} else if cfg!(target_arch = "aarch64") {
    183 // EM_AARCH64
} else if cfg!(target_arch = "riscv64") {
    243 // EM_RISCV
} else {
    0 // EM_NONE: no file matches; a port names its machine here
};

/// Why an image is not one this host can load.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ElfProblem {
    /// Not an ELF file at all (or not one of this host's kind): a foreign file that a
    /// default plugin folder may skip.
    Foreign(String),
    /// An ELF shared library of this host's kind whose structure does not fit in the file:
    /// truncated or corrupt. Always an error.
    Corrupt(String),
}

impl fmt::Display for ElfProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ElfProblem::Foreign(s) | ElfProblem::Corrupt(s) => f.write_str(s),
        }
    }
}

fn u16_at(b: &[u8], off: usize) -> u16 {
    u16::from_le_bytes([b[off], b[off + 1]])
}

fn u32_at(b: &[u8], off: usize) -> u32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[off..off + 4]);
    u32::from_le_bytes(a)
}

fn u64_at(b: &[u8], off: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[off..off + 8]);
    u64::from_le_bytes(a)
}

/// The end of `[offset, offset + size)`, when it lies inside a file of `len` bytes.
fn inside(offset: u64, size: u64, len: u64) -> Option<u64> {
    offset.checked_add(size).filter(|&end| end <= len)
}

fn truncated(what: &str, offset: u64, size: u64, len: u64) -> ElfProblem {
    ElfProblem::Corrupt(format!(
        "it is truncated or corrupt: {what} spans bytes {offset}..{} but the file is {len} bytes",
        offset.saturating_add(size)
    ))
}

fn machine_name(m: u16) -> String {
    match m {
        3 => "x86 (32-bit)".into(),
        40 => "ARM (32-bit)".into(),
        62 => "x86-64".into(),
        183 => "AArch64".into(),
        243 => "RISC-V".into(),
        other => format!("machine {other}"),
    }
}

/// Checks that `image` is a complete ELF-64 little-endian shared object for this machine.
pub fn check(image: &[u8]) -> Result<(), ElfProblem> {
    let len = image.len() as u64;
    if image.is_empty() {
        return Err(ElfProblem::Foreign("the file is empty".into()));
    }
    if image.len() < 4 || &image[..4] != b"\x7fELF" {
        return Err(ElfProblem::Foreign(
            "it is not an ELF file (no \\x7fELF magic number)".into(),
        ));
    }
    if image.len() < EI_NIDENT {
        return Err(truncated(
            "the ELF identification",
            0,
            EI_NIDENT as u64,
            len,
        ));
    }
    if image[4] != ELFCLASS64 {
        return Err(ElfProblem::Foreign(format!(
            "it is not a 64-bit ELF file (class {})",
            image[4]
        )));
    }
    if image[5] != ELFDATA2LSB {
        return Err(ElfProblem::Foreign(format!(
            "it is not a little-endian ELF file (data encoding {})",
            image[5]
        )));
    }
    if image[6] != EV_CURRENT {
        return Err(ElfProblem::Foreign(format!(
            "unknown ELF version {}",
            image[6]
        )));
    }
    if image.len() < EHDR_SIZE {
        return Err(truncated("the ELF file header", 0, EHDR_SIZE as u64, len));
    }
    let e_type = u16_at(image, 16);
    let e_machine = u16_at(image, 18);
    if e_machine != HOST_MACHINE {
        return Err(ElfProblem::Foreign(format!(
            "it is built for {}, this executive runs on {}",
            machine_name(e_machine),
            machine_name(HOST_MACHINE)
        )));
    }
    if e_type != ET_DYN {
        let what = match e_type {
            1 => "a relocatable object (.o)".to_string(),
            2 => "an executable (ET_EXEC)".to_string(),
            4 => "a core dump".to_string(),
            t => format!("ELF type {t}"),
        };
        return Err(ElfProblem::Foreign(format!(
            "it is {what}, not a shared library (ET_DYN)"
        )));
    }
    let phoff = u64_at(image, 32);
    let shoff = u64_at(image, 40);
    let ehsize = u16_at(image, 52) as usize;
    let phentsize = u16_at(image, 54) as usize;
    let phnum = u16_at(image, 56) as u64;
    let shentsize = u16_at(image, 58) as usize;
    let mut shnum = u16_at(image, 60) as u64;
    if ehsize != EHDR_SIZE {
        return Err(ElfProblem::Corrupt(format!(
            "it is corrupt: its ELF header size is {ehsize}, not {EHDR_SIZE}"
        )));
    }
    if phnum == 0 {
        return Err(ElfProblem::Corrupt(
            "it is corrupt: it has no program headers, so nothing to load".into(),
        ));
    }
    if phentsize != PHDR_SIZE {
        return Err(ElfProblem::Corrupt(format!(
            "it is corrupt: its program-header entry size is {phentsize}, not {PHDR_SIZE}"
        )));
    }
    let ph_bytes = phnum * PHDR_SIZE as u64;
    if inside(phoff, ph_bytes, len).is_none() {
        return Err(truncated("the program-header table", phoff, ph_bytes, len));
    }
    let mut loads = 0u32;
    let mut dynamic = false;
    for i in 0..phnum {
        let at = (phoff + i * PHDR_SIZE as u64) as usize;
        let p_type = u32_at(image, at);
        let p_offset = u64_at(image, at + 8);
        let p_filesz = u64_at(image, at + 32);
        let p_memsz = u64_at(image, at + 40);
        if p_type == PT_LOAD {
            loads += 1;
            if inside(p_offset, p_filesz, len).is_none() {
                return Err(truncated(
                    &format!("its loadable segment {loads} (program header {i})"),
                    p_offset,
                    p_filesz,
                    len,
                ));
            }
            if p_filesz > p_memsz {
                return Err(ElfProblem::Corrupt(format!(
                    "it is corrupt: loadable segment {loads} has {p_filesz} bytes in the file \
                     but only {p_memsz} in memory"
                )));
            }
        } else if p_type == PT_DYNAMIC {
            dynamic = true;
            if inside(p_offset, p_filesz, len).is_none() {
                return Err(truncated("its dynamic section", p_offset, p_filesz, len));
            }
        }
    }
    if loads == 0 {
        return Err(ElfProblem::Corrupt(
            "it is corrupt: it has no loadable segment".into(),
        ));
    }
    if !dynamic {
        return Err(ElfProblem::Foreign(
            "it has no dynamic section, so it is not a shared library".into(),
        ));
    }
    if shoff != 0 {
        if shentsize != SHDR_SIZE {
            return Err(ElfProblem::Corrupt(format!(
                "it is corrupt: its section-header entry size is {shentsize}, not {SHDR_SIZE}"
            )));
        }
        if shnum == 0 {
            // More than 0xff00 sections: the count is section 0's sh_size (gABI).
            if inside(shoff, SHDR_SIZE as u64, len).is_none() {
                return Err(truncated(
                    "the section-header table",
                    shoff,
                    SHDR_SIZE as u64,
                    len,
                ));
            }
            shnum = u64_at(image, shoff as usize + 32);
        }
        let sh_bytes = shnum.saturating_mul(SHDR_SIZE as u64);
        if inside(shoff, sh_bytes, len).is_none() {
            return Err(truncated("the section-header table", shoff, sh_bytes, len));
        }
        for i in 0..shnum {
            let at = (shoff + i * SHDR_SIZE as u64) as usize;
            let sh_type = u32_at(image, at + 4);
            let sh_offset = u64_at(image, at + 24);
            let sh_size = u64_at(image, at + 32);
            if sh_type != SHT_NOBITS && inside(sh_offset, sh_size, len).is_none() {
                return Err(truncated(&format!("section {i}"), sh_offset, sh_size, len));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A minimal ELF-64 shared object laid out by hand: header, two program headers (one
    /// PT_LOAD over the whole file, one PT_DYNAMIC), 64 bytes of payload, no sections.
    fn tiny() -> Vec<u8> {
        let mut b = vec![0u8; EHDR_SIZE + 2 * PHDR_SIZE + 64];
        let len = b.len() as u64;
        b[..4].copy_from_slice(b"\x7fELF");
        b[4] = ELFCLASS64;
        b[5] = ELFDATA2LSB;
        b[6] = EV_CURRENT;
        b[16..18].copy_from_slice(&ET_DYN.to_le_bytes());
        b[18..20].copy_from_slice(&HOST_MACHINE.to_le_bytes());
        b[32..40].copy_from_slice(&(EHDR_SIZE as u64).to_le_bytes());
        b[52..54].copy_from_slice(&(EHDR_SIZE as u16).to_le_bytes());
        b[54..56].copy_from_slice(&(PHDR_SIZE as u16).to_le_bytes());
        b[56..58].copy_from_slice(&2u16.to_le_bytes());
        let ph = |b: &mut Vec<u8>, i: usize, ty: u32, off: u64, size: u64| {
            let at = EHDR_SIZE + i * PHDR_SIZE;
            b[at..at + 4].copy_from_slice(&ty.to_le_bytes());
            b[at + 8..at + 16].copy_from_slice(&off.to_le_bytes());
            b[at + 32..at + 40].copy_from_slice(&size.to_le_bytes());
            b[at + 40..at + 48].copy_from_slice(&size.to_le_bytes());
        };
        ph(&mut b, 0, PT_LOAD, 0, len);
        ph(&mut b, 1, PT_DYNAMIC, len - 64, 64);
        b
    }

    #[test]
    fn a_complete_image_passes_and_every_cut_of_it_fails() {
        let img = tiny();
        check(&img).unwrap();
        for cut in 0..img.len() {
            let e = check(&img[..cut]).unwrap_err();
            match cut {
                0..=3 => assert!(matches!(e, ElfProblem::Foreign(_)), "{cut}: {e}"),
                _ => assert!(
                    matches!(e, ElfProblem::Corrupt(_)) && e.to_string().contains("truncated"),
                    "{cut}: {e}"
                ),
            }
        }
        // Cut by one byte: the segment, 240 bytes long (64 + 2·56 + 64), does not fit in 239.
        let e = check(&img[..img.len() - 1]).unwrap_err().to_string();
        assert!(
            e.contains("loadable segment 1") && e.contains("0..240") && e.contains("239 bytes"),
            "{e}"
        );
    }

    #[test]
    fn wrong_class_machine_or_type_is_foreign() {
        let mut img = tiny();
        img[4] = 1;
        assert!(check(&img).unwrap_err().to_string().contains("64-bit"));
        let mut img = tiny();
        img[18..20].copy_from_slice(&40u16.to_le_bytes());
        assert!(check(&img).unwrap_err().to_string().contains("ARM"));
        let mut img = tiny();
        img[16..18].copy_from_slice(&2u16.to_le_bytes());
        assert!(check(&img).unwrap_err().to_string().contains("ET_DYN"));
        assert_eq!(
            check(b"").unwrap_err(),
            ElfProblem::Foreign("the file is empty".into())
        );
    }

    #[test]
    fn a_section_table_past_the_end_is_refused() {
        let mut img = tiny();
        let len = img.len() as u64;
        img[40..48].copy_from_slice(&(len - 10).to_le_bytes());
        img[58..60].copy_from_slice(&(SHDR_SIZE as u16).to_le_bytes());
        img[60..62].copy_from_slice(&1u16.to_le_bytes());
        let e = check(&img).unwrap_err().to_string();
        assert!(e.contains("section-header table"), "{e}");
    }
}
