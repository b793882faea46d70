"""Remote control of the viewer over OSC (``freeform view --osc PORT``) and MIDI knobs
(``--midi``); see docs/remote.md.

Modules, from the bottom: ``addresses`` (the address space as a table, and the pure decoding of
one message into a command, with its values checked and clamped), ``server`` (the UDP socket on
its own thread: it only parses datagrams and queues them), ``midi`` (a controller's knobs as
the messages they stand for, queued the same way), ``control`` (the
:class:`~freeform.viewer.remote.control.Remote` the application owns: at the start of every
frame it takes the queued messages and applies them on the frame's thread, through the same
state fields and actions the panel and the keys use; after the frame it sends the replies).
"""
