"""What the report says while it runs, and how busy the machine was while
it timed.

Progress: on a terminal one line rewritten in place; anywhere else (a CI
log, a pipe) one plain line per step, each with the time since the start.
A step that runs long (a physics reference, the largest scale render) is
repeated with "still running" every HEARTBEAT_S seconds, so a log never
goes quiet for longer than that.

Load: the 1-minute load average (/proc/loadavg) before and after every
timed run. A timing during which it exceeded the number of cores was made
on a machine with more work than cores: its numbers say more about the
neighbours than about dropref, and the headlines say so.
"""
import os
import sys
import threading
import time

HEARTBEAT_S = 20.0


def _clock(seconds):
    m, s = divmod(int(seconds), 60)
    return f"{m:2d}:{s:02d}"


class Progress:
    """Callable with the text of the step that starts now."""

    def __init__(self, stream=None, tty=None, heartbeat_s=HEARTBEAT_S):
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty() if tty is None else tty
        self.heartbeat_s = heartbeat_s
        self.t0 = time.monotonic()
        self.prefix = ""
        self.current = None
        self.step_t0 = self.t0
        self.last_emit = self.t0
        self.width = 0
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._beat, daemon=True)
        self.thread.start()

    def section(self, text):
        """The part of the report every following step belongs to."""
        with self.lock:
            self.prefix = text
        self(None)

    def __call__(self, text):
        with self.lock:
            self.current = text
            self.step_t0 = time.monotonic()
            self._emit("")

    def _line(self, suffix):
        what = ": ".join(x for x in (self.prefix, self.current) if x)
        return f"[{_clock(time.monotonic() - self.t0)}] {what}{suffix}"

    def _emit(self, suffix):
        line = self._line(suffix)
        if self.tty:
            line = line[:110]
            self.stream.write("\r" + line + " " * max(0, self.width - len(line)))
            self.width = len(line)
        else:
            self.stream.write(line + "\n")
        self.stream.flush()
        self.last_emit = time.monotonic()

    def _beat(self):
        while not self.stop.wait(1.0):
            with self.lock:
                now = time.monotonic()
                if now - self.last_emit >= self.heartbeat_s:
                    self._emit(f" (still running, {now - self.step_t0:.0f} s)")

    def close(self):
        self.stop.set()
        self.thread.join()
        if self.tty and self.width:
            self.stream.write("\n")
            self.stream.flush()


def load_1min():
    """The 1-minute load average (NaN where /proc/loadavg cannot be read)."""
    try:
        with open("/proc/loadavg") as f:
            return float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return float("nan")


class LoadLog:
    """The load before and after each timed run, by the report section
    that ran it."""

    def __init__(self, cores=None):
        self.cores = cores or os.cpu_count() or 1
        self.section = None
        self.samples = []  # (section, what, before, after)

    def around(self, what, fn):
        """Runs fn() as one timed run and records the load around it."""
        before = load_1min()
        result = fn()
        self.samples.append((self.section, what, before, load_1min()))
        return result

    def reuse(self, what):
        """Counts the last run named `what` (a cached result read again)
        as a timing of the current section too."""
        last = next((s for s in reversed(self.samples) if s[1] == what), None)
        if last and not any(s[0] == self.section and s[1] == what for s in self.samples):
            self.samples.append((self.section,) + last[1:])

    def loaded(self, section=None):
        """(timings, timings under load, the highest load seen) of one
        section (of the whole run when None); under load: the load before
        or after exceeded the cores."""
        mine = [s for s in self.samples if section in (None, s[0])]
        over = [s for s in mine if max(s[2], s[3]) > self.cores]
        peak = max((max(s[2], s[3]) for s in mine), default=float("nan"))
        return len(mine), len(over), peak

    def warning(self, section=None):
        """The headline's warning, or None when every timing ran with no
        more load than cores."""
        n, over, peak = self.loaded(section)
        if not over:
            return None
        return (f"measured under load {peak:.1f} on {self.cores} cores: timings unreliable "
                f"({over} of {n} timings ran with the load above the cores)")
