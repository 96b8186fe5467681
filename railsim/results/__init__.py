"""Results of a run: a streaming MCAP file of protobuf messages.

* :class:`RunWriter` (:mod:`railsim.results.writer`): the simulation logs each
  output step; chunks reach the file as they fill, so a killed run leaves a
  readable prefix.
* :func:`read_run`, :func:`channels` (:mod:`railsim.results.reader`): back to
  numpy arrays; cut or unfinished files read up to the last complete chunk.
* :func:`info_text`, :func:`print_info` (:mod:`railsim.results.info`): the
  ``railsim info RUN.mcap`` text.

Message schemas (:mod:`railsim.results.schema`) are embedded in the file as
protobuf ``FileDescriptorSet`` records; ``/tf`` uses ``foxglove.FrameTransform``
so Foxglove, Lichtblick and Rerun show the bodies.
"""

from railsim.results.info import info_text, print_info
from railsim.results.reader import ChannelInfo, PatchStrips, RunData, channels, read_run
from railsim.results.writer import RunWriter

__all__ = ["RunWriter", "read_run", "channels", "RunData", "ChannelInfo", "PatchStrips", "info_text", "print_info"]
