# blindnavd configuration (installed as /etc/blindnav/blindnavd.yaml). Every key is optional except
# camera.calibration; unknown keys are refused, so a misspelt key is an error, not a silent default.
# Check a file with: blindnavd --config FILE --check-config

camera:
  source: v4l2                 # v4l2 (the glasses' camera) | replay (a recorded sequence)
  device: /dev/video0          # V4L2 device (udev gives the glasses' camera a stable /dev/blindnav-camera)
  calibration: /etc/blindnav/camera.yaml   # ORB-SLAM or OpenCV camera YAML: size, fps, intrinsics, ORB settings,
                               # and for a rolling-shutter sensor Camera.readout (s, top row to bottom row)
  replay: ""                   # for source: replay, a TUM / KITTI / EuRoC folder, image folder or video
  real_time: true              # replay paced by its timestamps; false: as fast as the pipeline takes frames
  retry_s: 2                   # reopen a vanished camera this often

maps:
  store: /var/lib/blindnav/maps   # one NAME.map per route
  usb_mount: /media/blindnav      # where udev + systemd mount a USB stick
  usb_folder: blindnav-maps       # maps on the stick; recorded maps are exported to its from-device/ folder
  max_map_bytes: 67108864         # larger files are refused
  usb_poll_s: 2

audio:
  device: default              # ALSA PCM name
  sample_rate: 22050
  volume: 0.9                  # 0..1
  voice: en                    # espeak-ng voice
  words_per_minute: 190
  alsa_config: ""              # extra ALSA configuration text (tests define a PCM of type file here)

haptics:
  backend: gpio                # gpio | in_process (no hardware: changes are only counted) | none
  chip: gpiochip0
  lines: [17, 27]              # left motor, right motor
  max_on_s: 0.5                # no motor stays on longer than this, whatever happens

buttons:
  backend: hid                 # hid | none (the control socket still works)
  vendor_id: 0x1209
  product_id: 0x0001
  layout:                      # which bit of which input report byte is which button
    main: {byte: 1, mask: 0x01}
    mode: {byte: 1, mask: 0x02}
  actions:                     # gesture -> action; actions: next_mode stop repeat status next_map reverse
    main: {press: repeat, long: status, double: reverse}      #   record verify navigate idle
    mode: {press: next_mode, long: stop, double: next_map}
  long_press_s: 0.8
  double_press_s: 0.35

guidance:
  eye_height_m: 1.6            # camera height above the floor: gives the map its metric scale
  off_route_m: 0.60            # warn beyond this distance from the route
  back_on_route_m: 0.45        # and say "back on route" below this
  warn_distance_m: 2.5         # obstacles on the path nearer than this are announced
  method: heading              # heading (default) | paper (the published method's rule)
  directions: words            # how turns are said: words ("turn left") | clock ("turn to 9 o'clock") | degrees
  turn_ahead_m: 4.0            # a turn of the route is announced once this far ahead

detector:
  model: none                  # a models/manifest.json name (e.g. yolo-fastest-1.1-xl), or none
  dir: /usr/share/blindnav/models/yolo-fastest-1.1-xl
  manifest: /usr/share/blindnav/models/manifest.json
  rate_hz: 5
  threads: 1

state_file: /var/lib/blindnav/state.json
control_socket: /run/blindnav/control.sock
events_out: ""                 # optional JSON lines of every frame and announcement
