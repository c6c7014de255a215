"""The real kernel, started by jupyter_client as Jupyter starts it, one process per module:
cells, their stream text, located errors, drawings, completion, inspection, interrupt,
refused requests and restart (last: it ends the session the other tests share)."""
from __future__ import annotations

import base64
import shutil
import time
from pathlib import Path
from typing import Any

import pytest
from jupyter_client.kernelspec import KernelSpecManager
from jupyter_client.manager import KernelManager

TIMEOUT = 30

BOOLEAN = ("b = box(point(-1, -0.6, -0.25), 2, 1.2, 0.5);\n"
           "c = con2(point(0, 0, -1.5), vector(0, 0, 3), 0.7, 0.3, 3);\n"
           "d = b - c;\nvolume(d);\n")


class Kernel:
    """A running kernel and a client, with a helper that runs one cell to its end."""

    def __init__(self, km: KernelManager, work: Path) -> None:
        self.km = km
        self.work = work
        self.connect()

    def connect(self) -> None:
        self.kc = self.km.client()
        self.kc.start_channels()
        self.kc.wait_for_ready(timeout=60)

    def reply(self, msg_id: str) -> dict:
        while True:
            msg = self.kc.get_shell_msg(timeout=TIMEOUT)
            if msg["parent_header"].get("msg_id") == msg_id:
                return msg

    def iopub(self, msg_id: str) -> list[dict]:
        """The messages a request caused, up to the kernel's going idle."""
        got = []
        while True:
            msg = self.kc.get_iopub_msg(timeout=TIMEOUT)
            if msg["parent_header"].get("msg_id") != msg_id:
                continue
            if msg["msg_type"] == "status":
                if msg["content"]["execution_state"] == "idle":
                    return got
                continue
            got.append(msg)

    def run(self, code: str, **kw: Any) -> tuple[dict, list[dict]]:
        # stop_on_error=False: after an error reply ipykernel aborts the requests that reach it
        # before it has finished aborting (a notebook's "run all" stops); our next cell could
        # be one of them, by timing alone
        msg_id = self.kc.execute(code, stop_on_error=False, **kw)
        out = self.iopub(msg_id)
        return self.reply(msg_id)["content"], out


def _types(msgs: list[dict]) -> list[str]:
    return [m["msg_type"] for m in msgs if m["msg_type"] != "execute_input"]


def _stdout(msgs: list[dict], name: str = "stdout") -> str:
    return "".join(m["content"]["text"] for m in msgs
                   if m["msg_type"] == "stream" and m["content"]["name"] == name)


def _drawings(msgs: list[dict]) -> list[dict]:
    return [m["content"]["data"] for m in msgs if m["msg_type"] == "display_data"]


@pytest.fixture(scope="module")
def kernel(jupyter_env, tmp_path_factory):
    work = tmp_path_factory.mktemp("notebook_dir")
    ksm = KernelSpecManager(kernel_dirs=[str(Path(jupyter_env["JUPYTER_PATH"]) / "kernels")])
    km = KernelManager(kernel_name="irilike", kernel_spec_manager=ksm,
                       connection_file=str(work.parent / f"{work.name}-kernel.json"))
    km.start_kernel(cwd=str(work), env=jupyter_env)
    k = Kernel(km, work)
    yield k
    k.kc.stop_channels()
    km.shutdown_kernel(now=True)


def test_kernel_info_names_the_language_and_its_lexer(kernel):
    kernel.kc.kernel_info()
    info = kernel.kc.get_shell_msg(timeout=TIMEOUT)["content"]
    lang = info["language_info"]
    assert info["implementation"] == "irilike" and lang["name"] == "irilike"
    assert lang["pygments_lexer"] == "irilike" and lang["file_extension"] == ".irs"
    assert "debugger" not in info.get("supported_features", [])


def test_arithmetic_prints_and_echoes_in_order(kernel):
    reply, msgs = kernel.run('x = 1 + 2 * 3 ^ 2;\nprintf("%d\\n", list(x));\nx;\nx / 2;')
    assert reply["status"] == "ok" and reply["execution_count"] >= 1
    assert _stdout(msgs) == "19\n19\n9.5\n" and _types(msgs)[0] == "stream"


def test_output_shows_while_a_long_cell_runs(kernel):
    # about a second of loop between the two lines: the first is sent on its own, at once
    reply, msgs = kernel.run('printf("start\\n");\nfor (i = 1, 1, 1000000, t = i);\nprintf("end\\n");')
    assert reply["status"] == "ok"
    assert [m["content"]["text"] for m in msgs if m["msg_type"] == "stream"] == ["start\n", "end\n"]


def test_a_boolean_gives_its_volume(kernel):
    reply, msgs = kernel.run(BOOLEAN)
    assert reply["status"] == "ok" and _stdout(msgs) == "0.813156503338\n"


def test_an_error_is_located_by_cell_and_line_and_keeps_the_session(kernel):
    reply, msgs = kernel.run("y = 41;\nz = y + nope;\nw = 1;")
    n = reply["execution_count"]
    assert reply["status"] == "error" and reply["ename"] == "IritError"
    assert reply["evalue"] == f"<cell {n}>:2:9: error: undefined variable 'nope'"
    assert reply["traceback"] == [reply["evalue"], "    z = y + nope;", "            ^"]
    errors = [m["content"] for m in msgs if m["msg_type"] == "error"]
    assert errors == [{"ename": "IritError", "evalue": reply["evalue"], "traceback": reply["traceback"]}]
    assert _stdout(msgs, "stderr") == ""          # told once, as the error, not on stderr too
    reply, msgs = kernel.run("y + 1;\nw;")
    assert reply["status"] == "error" and _stdout(msgs) == "42\n"   # y kept, w never assigned
    assert reply["evalue"].startswith(f"<cell {n + 1}>:2:1: error: undefined variable 'w'")


def test_a_syntax_error_is_located_too(kernel):
    reply, _ = kernel.run("a = (2 + ;")
    assert reply["status"] == "error" and ">:1:10: syntax error" in reply["evalue"]


def test_warnings_go_to_stderr(kernel):
    reply, msgs = kernel.run('old = iritstate("NoSuchState", 1);')
    assert reply["status"] == "ok" and "unknown state 'NoSuchState'" in _stdout(msgs, "stderr")


def test_deep_recursion_works(kernel):
    reply, msgs = kernel.run("deep = function(n): if (n <= 0, return = 0, return = 1 + deep(n - 1));\n"
                             "deep(400);")
    assert reply["status"] == "ok" and _stdout(msgs) == "400\n"


def test_illustrate_shows_the_file_s_drawing_inline(kernel):
    reply, msgs = kernel.run('printf("before\\n");\n'
                             'illustrate(list(view_mat, d), "d.ps", "-s -l 0.02 -t 0.03", "-W 0.02 -d");\n'
                             'printf("after\\n");')
    assert reply["status"] == "ok"
    # in the order it happened; a notebook says what was written, as the shell does
    assert _types(msgs) == ["stream", "stream", "display_data", "stream"]
    assert "illustrate: wrote d.ps (EPS, " in _stdout(msgs, "stderr")
    (data,) = _drawings(msgs)
    assert data["text/plain"] == "<drawing of d.ps>"
    svg = data["image/svg+xml"]
    assert svg.startswith("<?xml") and "<svg" in svg and svg.count("stroke-width") > 50
    assert (kernel.work / "d.ps").read_bytes().startswith(b"%!PS-Adobe")
    if shutil.which("gs"):
        assert base64.b64decode(data["image/png"]).startswith(b"\x89PNG")
    # an SVG file is shown as written
    reply, msgs = kernel.run('illustrate(list(view_mat, d), "d.svg", "-t 0.03", "-W 0.02");')
    (data,) = _drawings(msgs)
    assert data["image/svg+xml"] == (kernel.work / "d.svg").read_text()
    assert not (kernel.work / "preview.svg").exists()


def test_view_shows_the_display_list_and_writes_no_preview_file(kernel):
    reply, msgs = kernel.run('iritstate("ViewFile", "mine.svg");\nview(d, 1);\nviewobj(c);')
    assert reply["status"] == "ok"
    (data,) = _drawings(msgs)                                   # one drawing for the cell
    assert data["text/plain"] == "<the display list: 2 objects>" and "<svg" in data["image/svg+xml"]
    assert _drawings(kernel.run("e = 1;")[1]) == []             # unchanged: not drawn again
    assert len(_drawings(kernel.run("interact(b);")[1])) == 1
    assert _drawings(kernel.run("viewclear();")[1]) == []       # empty: nothing to show
    files = sorted(p.name for p in kernel.work.iterdir())
    assert files == ["d.ps", "d.svg"], files                   # no preview.svg, no mine.svg


def test_a_display_list_that_cannot_be_drawn_is_the_cell_s_error(kernel):
    reply, msgs = kernel.run("huge = box(point(0, 0, 0), 1e9, 1, 1);\nview(huge, 1);")
    assert reply["status"] == "error" and _drawings(msgs) == []
    assert reply["evalue"].startswith("view: cannot draw the display list: coordinates too large to draw")
    reply, msgs = kernel.run("viewclear();\ny;")           # the session goes on
    assert reply["status"] == "ok" and _stdout(msgs) == "41\n"


def test_completion(kernel):
    kernel.run("my_teapot_count = 3;")
    for code, cursor, start, want in [("x = sph", 7, 4, "sphere"), ("my_tea", 6, 0, "my_teapot_count"),
                                      ('attrib(d, "Heat', 15, 11, "HeatWave"),
                                      ("n = sph + 1;", 7, 4, "spheresrf")]:
        kernel.kc.complete(code, cursor)
        content = kernel.kc.get_shell_msg(timeout=TIMEOUT)["content"]
        assert content["status"] == "ok" and want in content["matches"], (code, content)
        assert content["cursor_start"] == start and content["cursor_end"] == cursor


def test_inspection_shows_help(kernel):
    kernel.kc.inspect("b = sphere(", 11)
    content = kernel.kc.get_shell_msg(timeout=TIMEOUT)["content"]
    assert content["status"] == "ok" and content["found"]
    assert content["data"]["text/plain"].startswith("sphere(center, r)")
    kernel.kc.inspect("no_such_name", 5)
    content = kernel.kc.get_shell_msg(timeout=TIMEOUT)["content"]
    assert content["status"] == "ok" and not content["found"]
    # IPython's ?name in a cell of its own
    reply, msgs = kernel.run("?con2")
    assert reply["status"] == "ok" and _stdout(msgs).startswith("con2(")


def test_is_complete(kernel):
    for code, status in [("a = 1;", "complete"), ("a = (1 +", "incomplete"), ("a = (1 +\n", "invalid"),
                         ("?sphere", "complete"), ("", "complete")]:
        msg_id = kernel.kc.is_complete(code)
        assert kernel.reply(msg_id)["content"]["status"] == status, code


def test_user_expressions_are_refused_one_by_one(kernel):
    reply, _ = kernel.run("e = 2;", user_expressions={"twice": "e * 2"})
    assert reply["status"] == "ok"
    assert reply["user_expressions"]["twice"]["status"] == "error"
    assert "not supported yet" in reply["user_expressions"]["twice"]["evalue"]


def test_an_unknown_request_gets_an_error_reply_and_the_kernel_goes_on(kernel):
    msg = kernel.kc.session.msg("teleport_request", {"where": "mars"})
    kernel.kc.shell_channel.send(msg)
    reply = kernel.reply(msg["header"]["msg_id"])
    assert reply["msg_type"] == "teleport_reply" and reply["content"]["status"] == "error"
    assert "does not answer teleport_request" in reply["content"]["evalue"]
    # the control channel too: no debugger here, said in a reply (ipykernel's base would not answer)
    msg = kernel.kc.session.msg("debug_request", {"command": "initialize", "arguments": {}})
    kernel.kc.control_channel.send(msg)
    reply = kernel.kc.get_control_msg(timeout=TIMEOUT)
    assert reply["parent_header"]["msg_id"] == msg["header"]["msg_id"]
    assert reply["msg_type"] == "debug_reply" and reply["content"]["status"] == "error"
    assert _stdout(kernel.run("y;")[1]) == "41\n"


def test_exit_asks_the_front_end_to_leave(kernel):
    reply, msgs = kernel.run('exit();\nprintf("never\\n");')
    assert reply["status"] == "ok" and {"source": "ask_exit", "keepkernel": False} in reply["payload"]
    assert "never" not in _stdout(msgs) and "restart the kernel" in _stdout(msgs, "stderr")


def test_interrupt_stops_a_long_loop_and_keeps_the_session(kernel):
    msg_id = kernel.kc.execute("for (i = 1, 1, 100000000, x = i);", stop_on_error=False)
    while True:  # wait until it runs
        msg = kernel.kc.get_iopub_msg(timeout=TIMEOUT)
        if msg["parent_header"].get("msg_id") == msg_id and msg["msg_type"] == "execute_input":
            break
    time.sleep(0.3)
    t0 = time.monotonic()
    kernel.km.interrupt_kernel()
    reply = kernel.reply(msg_id)["content"]
    assert time.monotonic() - t0 < 5
    n = reply["execution_count"]
    assert reply["status"] == "error" and reply["evalue"] == f"<cell {n}>:1:1: stopped: interrupted"
    reply, msgs = kernel.run("i > 1;\ny;")
    assert reply["status"] == "ok" and _stdout(msgs) == "1\n41\n"


def test_restart_gives_a_fresh_session(kernel):
    kernel.km.restart_kernel(now=True)
    kernel.kc.stop_channels()
    kernel.connect()
    reply, msgs = kernel.run("y;")
    assert reply["status"] == "error" and "undefined variable 'y'" in reply["evalue"]
    assert reply["execution_count"] == 1
    reply, msgs = kernel.run("1 + 1;")
    assert _stdout(msgs) == "2\n"
