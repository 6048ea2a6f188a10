//! The command-line tools stop quietly when their reader goes away
//! (`edmd-bench --latency | head -1`), as Unix filters do, instead of
//! panicking on the next line they print (see `host::sigpipe`).

#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_edmd_bench_without_a_panic() {
    use std::io::{BufRead, BufReader};
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};

    let mut child = Command::new(env!("CARGO_BIN_EXE_edmd-bench"))
        .arg("--latency")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("edmd-bench runs");
    let mut first = String::new();
    // the reader is dropped at the end of the statement: the pipe closes
    // while the tool still has a dozen lines to measure and print
    BufReader::new(child.stdout.take().expect("piped stdout")).read_line(&mut first).expect("one line");
    assert!(first.contains("latency_kib"), "first line: {first}");
    let out = child.wait_with_output().expect("edmd-bench ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert_eq!(out.status.signal(), Some(libc::SIGPIPE), "status {:?}, stderr: {stderr}", out.status);
}
