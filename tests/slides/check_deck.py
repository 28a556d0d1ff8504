#!/usr/bin/env python3
"""Open a built deck in headless Chromium and check it as a presenter would see it.

    python3 tests/slides/check_deck.py DECK.html [--screenshots DIR] [--pdf FILE]

For every slide, at a 1280x720 window: nothing overflows the slide, every image
loaded, no TeX is left unrendered (a `$` or a `\\command` in the text, or a MathML
error), no Markdown is left as text (`# heading`, `{.class}`, `:::`). Then the keys: next, previous, first, last, go to slide N, and the
presenter window with the notes. Writes a PNG of every slide to DIR and, with
--pdf, the print layout, which must have one page per slide. Prints one line per
problem, `slide N (title): what`, and exits 1 if there was any (2: the browser failed).

Chromium is driven through its DevTools protocol over a websocket; the small
client below needs nothing beyond Python's standard library.
"""
import argparse
import base64
import json
import os
import pathlib
import re
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "support"))
import needs  # noqa: E402

WIDTH, HEIGHT = 1280, 720


class WebSocket:
    """Just enough of RFC 6455 for the DevTools protocol: masked text frames out,
    unmasked text frames in (fragmented or not)."""

    def __init__(self, url):
        m = re.match(r"ws://([^:/]+):(\d+)(/.*)", url)
        host, port, path = m.group(1), int(m.group(2)), m.group(3)
        self.sock = socket.create_connection((host, port), timeout=60)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET {path} HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                           "Sec-WebSocket-Version: 13\r\n\r\n").encode())
        response = b""
        while b"\r\n\r\n" not in response:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise ConnectionError("websocket handshake: connection closed")
            response += chunk
        if b" 101 " not in response.split(b"\r\n", 1)[0]:
            raise ConnectionError("websocket handshake refused: " + response.split(b"\r\n", 1)[0].decode())
        self.buffer = response.split(b"\r\n\r\n", 1)[1]

    def send(self, text):
        data = text.encode()
        header = bytes([0x81])
        n = len(data)
        if n < 126:
            header += bytes([0x80 | n])
        elif n < 65536:
            header += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            header += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        self.sock.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def _read(self, n):
        while len(self.buffer) < n:
            chunk = self.sock.recv(1 << 20)
            if not chunk:
                raise ConnectionError("websocket closed")
            self.buffer += chunk
        out, self.buffer = self.buffer[:n], self.buffer[n:]
        return out

    def receive(self):
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            payload = self._read(n)
            opcode = b0 & 0x0F
            if opcode == 0x8:
                raise ConnectionError("websocket closed by the browser")
            if opcode in (0x0, 0x1, 0x2):
                message += payload
                if b0 & 0x80:
                    return message.decode()


class Browser:
    """Headless Chromium with one page, spoken to through the DevTools protocol."""

    def __init__(self, url):
        exe = shutil.which("chromium") or shutil.which("chromium-browser")
        if not exe:
            raise RuntimeError(needs.problem("chromium"))
        self.profile = tempfile.mkdtemp(prefix="edubpt-chromium-")
        self.process = None
        try:
            self._start(exe, url)
        except BaseException:
            self.close()
            raise

    def _start(self, exe, url):
        self.process = subprocess.Popen(
            [exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--disable-extensions", "--disable-background-networking", "--hide-scrollbars",
             "--remote-debugging-port=0", f"--user-data-dir={self.profile}",
             f"--window-size={WIDTH},{HEIGHT}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = pathlib.Path(self.profile, "DevToolsActivePort")
        deadline = time.time() + 60
        while not port_file.exists() or len(port_file.read_text().split()) < 2:
            if time.time() > deadline or self.process.poll() is not None:
                raise RuntimeError("chromium did not start")
            time.sleep(0.1)
        self.port = int(port_file.read_text().split()[0])
        self.next_id = 0
        self.events = []
        self.ws = WebSocket(self._page_socket())
        self.call("Page.enable")
        self.call("Runtime.enable")
        self.navigate(url)

    def _page_socket(self):
        deadline = time.time() + 30
        while time.time() < deadline:
            pages = self.targets()
            if pages:
                return pages[0]["webSocketDebuggerUrl"]
            time.sleep(0.1)
        raise RuntimeError("chromium has no page")

    def targets(self):
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/json/list") as r:
            return [t for t in json.load(r) if t["type"] == "page"]

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.receive())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error'].get('message')}")
                return message.get("result", {})
            self.events.append(message)

    def wait_event(self, name, timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline:
            for i, e in enumerate(self.events):
                if e.get("method") == name:
                    return self.events.pop(i)
            self.events.append(json.loads(self.ws.receive()))
        raise RuntimeError(f"no {name} within {timeout} s")

    def navigate(self, url):
        self.events.clear()
        self.call("Page.navigate", url=url)
        self.wait_event("Page.loadEventFired")

    def eval(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError("page script failed: " + json.dumps(result["exceptionDetails"])[:400])
        return result["result"].get("value")

    def key(self, key):
        codes = {"ArrowRight": 39, "ArrowLeft": 37, "Home": 36, "End": 35, "Enter": 13,
                 "PageDown": 34, "PageUp": 33, " ": 32}
        code = codes.get(key, ord(key.upper()) if len(key) == 1 else 0)
        text = key if len(key) == 1 else ("\r" if key == "Enter" else "")
        common = dict(key=key, windowsVirtualKeyCode=code, nativeVirtualKeyCode=code)
        self.call("Input.dispatchKeyEvent", type="keyDown" if text else "rawKeyDown", text=text, **common)
        self.call("Input.dispatchKeyEvent", type="keyUp", **common)

    def close(self):
        if self.process is not None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


# Measured in the page for one slide: what overflows its box, which images did not
# load, where TeX was left as text.
SLIDE_PROBLEMS = r"""
(() => {
  const slide = document.querySelectorAll('#title-block-header, section.level1')[deck.current()];
  const box = slide.getBoundingClientRect();
  const problems = [];
  if (slide.scrollHeight > slide.clientHeight + 1 || slide.scrollWidth > slide.clientWidth + 1)
    problems.push(`content overflows the slide (${slide.scrollWidth}x${slide.scrollHeight} in ${slide.clientWidth}x${slide.clientHeight})`);
  for (const e of slide.querySelectorAll('*')) {
    if (e.closest('.notes')) continue;
    const r = e.getBoundingClientRect();
    if (r.width === 0 && r.height === 0) continue;
    if (r.right > box.right + 1 || r.bottom > box.bottom + 1 || r.left < box.left - 1 || r.top < box.top - 1) {
      problems.push(`<${e.tagName.toLowerCase()}> "${(e.textContent || e.getAttribute('src') || '').trim().slice(0, 40)}" extends past the slide's edge`);
      break;
    }
    if (e.scrollWidth > e.clientWidth + 1 && getComputedStyle(e).overflowX !== 'visible' && e.clientWidth > 0) {
      problems.push(`<${e.tagName.toLowerCase()}> "${e.textContent.trim().slice(0, 40)}" is cut off (scrolls sideways)`);
      break;
    }
  }
  for (const img of slide.querySelectorAll('img')) {
    const src = img.getAttribute('src') || '';
    if (!img.complete || img.naturalWidth === 0)
      problems.push(`image did not load: ${src.startsWith('data:') ? src.slice(0, 30) + '…' : src}`);
    else if (!src.startsWith('data:'))
      problems.push(`image is not embedded: ${src}`);
  }
  const walker = document.createTreeWalker(slide, NodeFilter.SHOW_TEXT);
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const p = n.parentElement;
    if (p.closest('code, pre, math, .notes, script, style')) continue;
    if (/\$|\\[A-Za-z]+/.test(n.textContent)) {
      problems.push(`raw TeX left in the text: "${n.textContent.trim().slice(0, 50)}"`); break;
    }
    if (/\{[.#][A-Za-z]|^\s*:::|(^|\n)\s*#+ \S/.test(n.textContent)) {
      problems.push(`Markdown left as text (a heading or block not separated by a blank line?): "${n.textContent.trim().slice(0, 50)}"`); break;
    }
  }
  if (slide.querySelector('merror'))
    problems.push('MathML error: ' + slide.querySelector('merror').textContent.slice(0, 50));
  return problems;
})()
"""


def check(deck, screenshots=None, pdf=None):
    problems = []
    browser = Browser(pathlib.Path(deck).resolve().as_uri())
    try:
        browser.call("Emulation.setDeviceMetricsOverride", width=WIDTH, height=HEIGHT,
                     deviceScaleFactor=1, mobile=False)
        count = browser.eval("deck.count")
        if screenshots:
            pathlib.Path(screenshots).mkdir(parents=True, exist_ok=True)
            for old in pathlib.Path(screenshots).glob("slide-*.png"):
                old.unlink()
        for i in range(count):
            browser.eval(f"deck.show({i})")
            title = browser.eval("(document.querySelectorAll('#title-block-header, section.level1')"
                                 "[deck.current()].querySelector('h1') || {textContent: ''}).textContent")
            for p in browser.eval(SLIDE_PROBLEMS):
                problems.append(f"slide {i + 1} ({' '.join(title.split())[:50]}): {p}")
            if screenshots:
                shot = browser.call("Page.captureScreenshot", format="png")["data"]
                pathlib.Path(screenshots, f"slide-{i + 1:03d}.png").write_bytes(base64.b64decode(shot))

        # The keys, sent as a keyboard would.
        def at(expected, after):
            now = browser.eval("deck.current()") + 1
            if now != expected:
                problems.append(f"keys: after {after} the deck shows slide {now}, not {expected}")
        browser.eval("deck.show(0)")
        browser.key("ArrowRight"); at(2, "Right on slide 1")
        browser.key(" "); at(3, "Space on slide 2")
        browser.key("ArrowLeft"); at(2, "Left on slide 3")
        browser.key("End"); at(count, "End")
        browser.key("ArrowRight"); at(count, "Right on the last slide")
        browser.key("Home"); at(1, "Home")
        browser.key("ArrowLeft"); at(1, "Left on slide 1")
        target = max(1, min(count - 1, 12))
        for digit in str(target):
            browser.key(digit)
        browser.key("Enter"); at(target, f"typing {target} and Enter")
        counter = browser.eval("document.getElementById('slide-number').textContent")
        if counter != f"{target} / {count}":
            problems.append(f"counter: shows '{counter}' on slide {target} of {count}")
        if browser.eval("location.hash") != f"#{target}":
            problems.append("the address does not keep the slide number")

        # The presenter window shows the current slide's notes and follows the deck.
        before = len(browser.targets())
        browser.key("s")
        if not browser.eval("!!deck.presenter()"):
            problems.append("presenter: key S opened no window")
        else:
            if len(browser.targets()) <= before:
                problems.append("presenter: no second window")
            expected = browser.eval("(document.querySelectorAll('#title-block-header, section.level1')"
                                    "[deck.current()].querySelector('.notes') || {textContent: ''}).textContent.trim()")
            shown = browser.eval("deck.presenter().document.getElementById('notes').textContent.trim()")
            if expected and shown != expected:
                problems.append(f"presenter: slide {target}'s notes are not shown")
            browser.key("ArrowRight")
            now = browser.eval("deck.presenter().document.getElementById('now').textContent")
            if not now.startswith(f"{target + 1} / "):
                problems.append(f"presenter: after Right it shows '{now[:30]}'")
        browser.key("t")
        if not browser.eval("document.body.classList.contains('show-notes')"):
            problems.append("notes view: key T did not show the notes")

        # Print layout: one page per slide.
        if pdf:
            data = base64.b64decode(browser.call("Page.printToPDF", preferCSSPageSize=True,
                                                 printBackground=True)["data"])
            pathlib.Path(pdf).write_bytes(data)
            pages = len(re.findall(rb"/Type\s*/Page(?![s\w])", data))
            if pages != count:
                problems.append(f"print: {pages} pages for {count} slides")
    finally:
        browser.close()
    return count, problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("deck")
    ap.add_argument("--screenshots")
    ap.add_argument("--pdf")
    args = ap.parse_args()
    if not pathlib.Path(args.deck).is_file():
        print(f"{args.deck}: no such file (tools/make-slides builds it)", file=sys.stderr)
        return 2
    try:
        count, problems = check(args.deck, args.screenshots, args.pdf)
    except (RuntimeError, ConnectionError, OSError) as e:
        print(f"check_deck: {e}", file=sys.stderr)
        return 2
    for p in problems:
        print(p)
    print(f"{args.deck}: {count} slides, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
