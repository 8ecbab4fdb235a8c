#!/usr/bin/python3
# Writes the frames Debian's python3-can (4.1) reads from a candump or ASC log, in the
# CSV form of `fovea decode --frames`: time,bus,id,ext,fd,brs,esi,rtr,err,dlc,data.
# Run by hand (never by the build): /usr/bin/python3 frames_with_python_can.py LOG > OUT
# ASC channels are written 1-based, as the file spells them (python-can counts from 0).
import sys
import can

path = sys.argv[1]
asc = path.lower().endswith(".asc")
reader = can.ASCReader(path) if asc else can.CanutilsLogReader(path)
print("time,bus,id,ext,fd,brs,esi,rtr,err,dlc,data")
for m in reader:
    bus = m.channel + 1 if asc else m.channel
    ident = f"{m.arbitration_id:08X}" if m.is_extended_id else f"{m.arbitration_id:03X}"
    if m.is_error_frame:
        ident = f"{m.arbitration_id:08X}"
    flags = [m.is_extended_id and not m.is_error_frame, m.is_fd, m.bitrate_switch,
             m.error_state_indicator, m.is_remote_frame, m.is_error_frame]
    print(f"{m.timestamp:.6f},{bus},{ident}," + ",".join(str(int(bool(x))) for x in flags) +
          f",{m.dlc},{bytes(m.data).hex().upper()}")
