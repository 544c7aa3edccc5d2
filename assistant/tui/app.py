"""``grasp-assistant run`` on a terminal: a full-screen Textual app around one ``Assistant``.

The app renders and routes; every decision is the ``Assistant``'s (the same one the line mode
drives). Each input — a typed line, a recognised utterance, a key such as Tab or ``u`` — is
handled on a worker thread, so the screen keeps drawing while the arm moves and a stop (Esc,
space, or the word) halts it at once: the arm is stopped first, then the stop goes through the
dialogue like any input (it cancels the rest of a compound command and is logged). What happens
to an input that arrives meanwhile is the session driver's rule (``dialogue.driver``), the line
mode's too: it waits its turn, and a stop drops what waited (the transcript says which).

While the arm moves the scene is redrawn from the arm's snapshot at ``FRAME_HZ``; when it is
still nothing is redrawn, so the idle app costs next to no CPU.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any, ClassVar

from textual import events, on, work
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.css.query import NoMatches
from textual.widgets import Footer, Input

from assistant.dialogue.assistant import Assistant
from assistant.dialogue.assistant import Message as AssistantMessage
from assistant.dialogue.driver import Halt, InputQueue, Start, speech_halts
from assistant.dialogue.messages import Finished
from assistant.dialogue.prompts import quoted, render
from assistant.dialogue.screen_words import render_app
from assistant.dialogue.types import ActionCompleted, Event, IntentInferred, UtteranceHeard
from assistant.language.types import ParseKind
from assistant.robot.guidance import grasp_guidance
from assistant.robot.views import GripperView, TableView, urdf_boxes
from assistant.tui import voice_feed as vf
from assistant.tui.keys import KeyActions, Typed
from assistant.tui.messages import (
    DialogueAdvanced,
    Logged,
    Replied,
    Said,
    VoiceChanged,
    while_shown,
)
from assistant.tui.voice_out import SPOKEN_KEYS
from assistant.tui.widgets import ArmPanel, LearnerPanel, ScenePanel, Transcript, VoicePanel
from assistant.tui.widgets.learner import AUTONOMY_SAID

_LOGGER = logging.getLogger(__name__)


FRAME_HZ = 15.0
"""Scene redraws per second while the arm moves (the arm's snapshot refreshes at 20 Hz)."""
SCENE_FROM_COLS = 70
"""Narrower than this, the scene is hidden so that the panels of words fit (app.tcss)."""
STATUS_FROM_ROWS = 22
"""Shorter than this, the learner and voice panels are hidden so the transcript keeps lines."""


class GraspApp(KeyActions, App[int]):
    """The full-screen front end.

    Args:
        assistant: the session (``build_assistant``), or a function that builds it: it is then
            built on a worker thread after the first frame (the simulator and the learner's
            tables take a second or two to load), and what is typed meanwhile waits for it.
        object_name: the target object (shown before the session is built).
        object_urdf: the target object's URDF, whose boxes the scene and guidance draw.
        voice: the voice feed (or a function of the built ``Assistant`` that makes it), or None
            for typed input only.
        no_microphone: why the app is not listening although it would by default (no
            microphone was found): said in the transcript and the voice panel.
        speaker: spoken replies, or None.
        learner_mode: ``off``, ``offline`` or ``online`` (shown in the learner panel).
    """

    CSS_PATH = "app.tcss"
    HORIZONTAL_BREAKPOINTS: ClassVar[list[tuple[int, str]]] = [
        (0, "-narrow"),
        (SCENE_FROM_COLS, "-normal"),
    ]
    VERTICAL_BREAKPOINTS: ClassVar[list[tuple[int, str]]] = [
        (0, "-short"),
        (STATUS_FROM_ROWS, "-tall"),
    ]
    TITLE = "Grasp Assistant"
    BINDINGS: ClassVar[list[Binding]] = [
        Binding("escape", "stop", "Stop", priority=True),
        Binding("space", "stop", "Stop", show=False, priority=True),
        Binding("ctrl+c", "interrupt", "Stop/quit", show=False, priority=True),
        Binding("escape", "keys", "Keys", priority=True),
        Binding("tab", "accept", "Accept", priority=True),
        Binding("enter", "type", "Type"),
        Binding("y", "say('yes')", "Yes"),
        Binding("n", "say('no')", "No"),
        Binding("u", "say('undo')", "Undo"),
        Binding("question_mark", "say('help')", "Help"),
        Binding("m", "mute", "Mute"),
        Binding("q", "quit", "Quit"),
        Binding("ctrl+t", "talk", "Talk", priority=True),
    ]

    def __init__(
        self,
        assistant: Assistant | Callable[[], Assistant],
        *,
        object_name: str,
        object_urdf: Any,
        voice: vf.VoiceFeed | Callable[[Assistant], vf.VoiceFeed | None] | None = None,
        no_microphone: str | None = None,
        speaker: Any | None = None,
        learner_mode: str = "off",
    ) -> None:
        super().__init__()
        self.assistant: Assistant | None = None
        self._build = assistant if not isinstance(assistant, Assistant) else None
        self._make_voice = (
            voice if callable(voice) and not isinstance(voice, vf.VoiceFeed) else None
        )
        self.voice: vf.VoiceFeed | None = None if self._make_voice else voice  # type: ignore[assignment]
        self._expect_voice = voice is not None
        self._no_microphone = no_microphone
        self.speaker = speaker
        self.learner_mode = learner_mode
        self.object_name = object_name
        self._boxes = urdf_boxes(object_urdf)
        self._table: TableView | None = None
        """The objects as last read from the simulator (once the session is built)."""
        self._inputs: InputQueue[Any] = InputQueue(self._is_stop, self._said)
        self._frames: Any = None
        self._said_narrow = False
        self._stops_understood = 0
        """Stops shown as understood when they halted a move, whose echo is not repeated."""
        if isinstance(assistant, Assistant):
            self._attach(assistant)
            if self._make_voice is not None:
                self.voice = self._make_voice(assistant)

    def _attach(self, assistant: Assistant) -> None:
        self.assistant = assistant
        assistant.on_message = self._said_from_worker
        assistant.on_event = self._event_from_worker
        self._table = TableView(assistant.robot, assistant.config.object_name, self._boxes)

    # --- layout ---------------------------------------------------------------------------

    def compose(self) -> ComposeResult:
        with Horizontal(id="main"):
            yield ScenePanel(id="scene")
            with Vertical(id="side"):
                yield ArmPanel(id="arm")
                with Horizontal(id="status"):
                    yield LearnerPanel(self.learner_mode, id="learner")
                    yield VoicePanel(
                        enabled=self._expect_voice,
                        hint="no microphone" if self._no_microphone else "--speech mic",
                        id="voice",
                    )
                yield Transcript(id="transcript")
        yield Input(placeholder="type a command: move down a little · help", id="command")
        yield Footer()

    def on_mount(self) -> None:
        self.sub_title = f"grasp the {self.object_name}"
        self._frames = self.set_interval(1.0 / FRAME_HZ, self.refresh_scene, pause=True)
        self.query_one("#command", Input).focus()
        if self.assistant is None:
            self._inputs.busy = True  # what is typed before the session is ready waits for it
            self.query_one(Transcript).note(render_app("starting"))
            self._build_session()
        else:
            self._session_ready()

    @work(thread=True, group="build", exit_on_error=False)
    def _build_session(self) -> None:
        assert self._build is not None
        try:
            assistant = self._build()
            voice = self._make_voice(assistant) if self._make_voice is not None else None
        except Exception as e:  # shown, and the app leaves with a message
            _LOGGER.exception("building the session failed")
            self.call_from_thread(self.exit, 1, message=f"grasp-assistant: {e}")
            return
        self.call_from_thread(self._built, assistant, voice)

    def _built(self, assistant: Assistant, voice: vf.VoiceFeed | None) -> None:
        self._attach(assistant)
        if self._make_voice is not None:
            self.voice = voice
        self._session_ready()
        waiting = self._inputs.finished()
        if waiting is not None:
            self._start(waiting)

    def _session_ready(self) -> None:
        assert self.assistant is not None
        transcript = self.query_one(Transcript)
        if self.assistant.intent is not None:
            self.query_one(LearnerPanel).explain(self.assistant.intent)
        how = "Say or type" if self.voice is not None else "Type"
        transcript.note(render_app("welcome", object=self.object_name, how=how), style="bold")
        for notice in getattr(self.assistant, "notices", ()):
            transcript.note(notice.text, style="yellow")
        if self.voice is None and self._no_microphone:
            transcript.note(self._no_microphone, style="yellow")
        if self.speaker is not None and not self.speaker.available:  # asked for, can't be heard
            transcript.note(render_app("no_voice_out"), style="yellow")
        writer = self.assistant.writer
        if writer is not None:
            transcript.note(render_app("logging", path=writer.path))
        self.refresh_scene()
        if self.voice is not None:
            self.query_one(VoicePanel).push_to_talk = self.voice.push_to_talk
            self._listen()  # the panel shows "starting" until the feed listens

    # --- what the panels show -------------------------------------------------------------

    def refresh_scene(self) -> None:
        """Redraw the scene and the arm panel from the arm's latest snapshot."""
        if self.assistant is None or self._table is None:
            return
        state = self.assistant.robot.state()
        moving = self.assistant.moving
        obj = self._table.target_at(state, moving=moving)
        scene = self.query_one(ScenePanel)
        scene.gripper, scene.target, scene.others = GripperView.of(state), obj, self._table.others
        arm = self.query_one(ArmPanel)
        # What to do next is for the pose the arm stops in: worked out when it is still (during
        # a move it would change every frame, and take the frame's time).
        if not arm.hints or not moving:
            arm.hints = grasp_guidance(state, obj, self._table.others)
        arm.state, arm.target = state, obj

    # --- inputs ---------------------------------------------------------------------------

    @on(Input.Submitted, "#command")
    def _submitted(self, event: Input.Submitted) -> None:
        line = event.value.strip()
        event.input.value = ""
        if line:
            self.submit(Typed(line))

    def submit(self, item: Any) -> None:
        """Handle a typed line (``Typed``) or a recognised utterance (``Heard``)."""
        transcript = self.query_one(Transcript)
        if isinstance(item, Typed):
            transcript.typed(item.text)
        if self.assistant is not None and self.assistant.done and self._is_meta(item, "quit"):
            self.exit(0)  # the session is over (grasped): the dialogue has nothing left to do
            return
        decision = self._inputs.submit(item)
        if isinstance(decision, Start):
            self._start(item)
        elif isinstance(decision, Halt):
            transcript.understood(self._parse_of(item))  # before the halt it causes
            self._stops_understood += 1
            self._stop_now()
            if decision.dropped:
                transcript.note(render_app("dropped", inputs=quoted(decision.dropped)), "yellow")
        else:
            transcript.note(render_app("after_move" if self.assistant else "once_ready"))

    @property
    def busy(self) -> bool:
        """An input is being handled (or the session being built): others wait for it."""
        return self._inputs.busy

    def _is_stop(self, item: Any) -> bool:
        return self.assistant is not None and self._parse_of(item).is_stop

    def _said(self, item: Any) -> str | None:
        return None if self.assistant is None else self._parse_of(item).text

    def _is_meta(self, item: Any, name: str) -> bool:
        if self.assistant is None:
            return False
        parse = self._parse_of(item)
        return parse.meta_name == name

    def _parse_of(self, item: Any) -> Any:
        assert self.assistant is not None
        return self.assistant.parser.parse(item.text) if isinstance(item, Typed) else item.parse

    def _start(self, item: Any) -> None:
        self._frames.resume()
        self.refresh_bindings()
        self._handle(item)

    @work(thread=True, group="dialogue")
    def _handle(self, item: Any) -> None:
        assert self.assistant is not None
        try:
            if isinstance(item, Typed):
                reply = self.assistant.handle_text(item.text, source="typed")
            else:
                reply = self.assistant.handle_heard(item)
        except Exception as e:  # the TUI-worker boundary (STYLE 17): log it, show one line
            _LOGGER.exception("handling %r failed", item)
            self.post_message(Replied(None, item, e))
            return
        self.post_message(Replied(reply, item))

    def _said_from_worker(self, message: AssistantMessage) -> None:
        if self.speaker is not None and message.key in SPOKEN_KEYS:
            self.speaker.say(message.text)  # before the move it may announce starts
        self.post_message(Said(message))

    def _event_from_worker(self, event: Event) -> None:
        self.post_message(DialogueAdvanced(event))

    def _stop_now(self) -> None:
        if self.assistant is not None:
            self.assistant.stop_now()
        if self.speaker is not None:
            self.speaker.hush()

    # --- what comes back ------------------------------------------------------------------

    @while_shown
    def on_said(self, message: Said) -> None:
        said = message.said
        self.query_one(Transcript).said(said.key, said.text)
        learner = self.query_one(LearnerPanel)
        if said.key == "prediction":
            learner.prediction = said.params.get("command")
            learner.probability = said.params.get("probability") or 0.0
        elif said.key in AUTONOMY_SAID:
            learner.autonomy = AUTONOMY_SAID[said.key]

    @while_shown
    def on_dialogue_advanced(self, message: DialogueAdvanced) -> None:
        event = message.event
        learner = self.query_one(LearnerPanel)
        if isinstance(event, UtteranceHeard):
            if event.parse.is_stop and self._stops_understood:
                self._stops_understood -= 1  # shown when it halted the move
            else:
                self.query_one(Transcript).understood(event.parse)
            if event.parse.kind is ParseKind.COMMAND:
                learner.prediction, learner.probability = None, 0.0
        elif isinstance(event, ActionCompleted):
            self.refresh_scene()
            if event.autonomous:
                result = event.result
                if result.reason == "stopped":
                    learner.autonomy = "stopped"
                elif event.action.kind != "rotate":  # a turn is followed by the approach itself
                    learner.autonomy = "done" if result.ok else "refused"
        elif isinstance(event, IntentInferred) and event.intent.stage is not None:
            learner.stage = event.intent.stage  # a window judged no stage: the last one stands
            learner.stage_probability = event.intent.stage_probability or 0.0

    @while_shown
    def on_replied(self, message: Replied) -> None:
        if message.error is not None:
            self.query_one(Transcript).note(
                render_app("failed", error=message.error), style="bold red"
            )
        self.refresh_scene()
        assert self.assistant is not None
        if self.assistant.done:
            self._inputs.drop()
            self._inputs.finished()
            self._frames.pause()
            self._stops_understood = 0
            if self.assistant.end_reason == "quit":
                self.exit(0)
                return
            self.query_one(Transcript).note(render(Finished()), "bold")
            self.refresh_bindings()
            return
        following = self._inputs.finished()
        if following is not None:
            self._start(following)
            return
        self._frames.pause()
        self.refresh_bindings()

    # --- the voice ------------------------------------------------------------------------

    @work(thread=True, group="voice", exit_on_error=False)
    def _listen(self) -> None:
        assert self.voice is not None
        try:
            self.voice.run(lambda e: self.post_message(VoiceChanged(e)))
        except Exception as e:  # no microphone, a bad file: say so and carry on typed
            self.post_message(VoiceChanged(vf.ListeningChanged("off", "no speech input")))
            self.post_message(Logged(render_app("no_speech", error=e)))

    @while_shown
    def on_voice_changed(self, message: VoiceChanged) -> None:
        event = message.event
        panel = self.query_one(VoicePanel)
        if isinstance(event, vf.ListeningChanged):
            panel.state = event.state
            if event.detail:  # a state without one keeps the last (why it went off)
                panel.detail = event.detail
            if event.detail == vf.NO_SPEECH:  # the panel is narrow: say it where it is read
                self.query_one(Transcript).note(render_app("nothing_heard"), style="yellow")
        elif isinstance(event, vf.LevelMeasured):
            panel.level_db = event.db
        elif isinstance(event, vf.NoiseWarned):
            panel.warning = event.text
        elif isinstance(event, vf.SpeechBegan):
            # Anything said during a move may be a stop: halt now, decide when it is heard.
            # Speech begun before the move is the next command, not a reaction to it.
            since = getattr(self.assistant, "moving_since", None)
            if self.busy and speech_halts(event.at, since):
                self._stop_now()
        elif isinstance(event, vf.UtteranceRecognized):
            self.query_one(Transcript).heard(event.heard, ignored=event.ignored)
            if not event.ignored:
                panel.warning = ""
                self.submit(event.heard)

    @while_shown
    def on_logged(self, message: Logged) -> None:
        self.query_one(Transcript).note(message.text, style="yellow")

    def on_descendant_focus(self) -> None:
        self.refresh_bindings()

    def on_resize(self, event: events.Resize) -> None:
        """Say once why the scene went (the breakpoint hides it in a narrow window)."""
        if event.size.width >= SCENE_FROM_COLS or self._said_narrow:
            return
        try:
            transcript = self.query_one(Transcript)
        except NoMatches:
            return
        self._said_narrow = True
        transcript.note(render_app("narrow", cols=event.size.width, need=SCENE_FROM_COLS))

    def on_unmount(self) -> None:
        if self.voice is not None:
            self.voice.close()
        if self.speaker is not None:
            self.speaker.close()
