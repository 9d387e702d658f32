//! The CPU a benchmark ran on, as `sph bench` prints it: model, logical CPUs, cache sizes and
//! the vector extensions the kernel reports (from Linux's `/proc/cpuinfo` and sysfs; "unknown"
//! elsewhere), so that every figure carries the machine that made it.

use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct Cpu {
    pub model: String,
    pub logical_cpus: usize,
    /// Per cache level and type, e.g. `L1d 48K`, `L2 2048K`, `L3 105M` (of CPU 0).
    pub caches: Vec<String>,
    /// Of `sse4_2 avx avx2 fma avx512f`, those the CPU has.
    pub vector_extensions: Vec<String>,
}

const EXTENSIONS: [&str; 5] = ["sse4_2", "avx", "avx2", "fma", "avx512f"];

impl Cpu {
    pub fn detect() -> Cpu {
        let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let field = |name: &str| {
            info.lines()
                .find(|l| l.split(':').next().is_some_and(|k| k.trim() == name))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        };
        let flags = field("flags").unwrap_or_default();
        let flags: Vec<&str> = flags.split_whitespace().collect();
        Cpu {
            model: field("model name").unwrap_or_else(|| "unknown".into()),
            logical_cpus: std::thread::available_parallelism().map_or(1, |n| n.get()),
            caches: caches(),
            vector_extensions: EXTENSIONS
                .iter()
                .filter(|e| flags.contains(e))
                .map(|e| e.to_string())
                .collect(),
        }
    }

    /// One line: `cpu: MODEL, N logical CPUs, caches …, extensions …`.
    pub fn line(&self) -> String {
        format!(
            "cpu: {}, {} logical CPUs, caches {}, extensions {}",
            self.model,
            self.logical_cpus,
            if self.caches.is_empty() {
                "unknown".to_string()
            } else {
                self.caches.join(" ")
            },
            if self.vector_extensions.is_empty() {
                "none found".to_string()
            } else {
                self.vector_extensions.join(" ")
            }
        )
    }
}

/// CPU 0's caches from sysfs.
fn caches() -> Vec<String> {
    let base = std::path::Path::new("/sys/devices/system/cpu/cpu0/cache");
    let mut out = Vec::new();
    for i in 0..8 {
        let dir = base.join(format!("index{i}"));
        let read = |f: &str| {
            std::fs::read_to_string(dir.join(f))
                .ok()
                .map(|s| s.trim().to_string())
        };
        let (Some(level), Some(kind), Some(size)) = (read("level"), read("type"), read("size"))
        else {
            break;
        };
        let kind = match kind.as_str() {
            "Data" => "d",
            "Instruction" => "i",
            _ => "",
        };
        out.push(format!("L{level}{kind} {size}"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_names_the_model_and_the_cpus() {
        let cpu = Cpu::detect();
        assert!(cpu.logical_cpus >= 1);
        let line = cpu.line();
        assert!(line.starts_with("cpu: "), "{line}");
        assert!(line.contains(&cpu.model), "{line}");
        if cfg!(target_os = "linux") {
            assert_ne!(cpu.model, "unknown", "Linux reports a model name");
        }
    }
}
