# The detector as the paper describes it. Every key is optional; unknown keys are rejected.
model:                 # SegNet shape (MATLAB segnetLayers(imageSize, 2, 3) defaults)
  width: 64            # filters per 3x3 convolution
  depth: 3             # encoder/decoder stages
  convs_per_stage: 2   # conv-BN-ReLU blocks per stage
detector:
  weights: null        # null: the weights shipped in the package
  threshold: 0.999     # p(aircraft) above which a pixel is a candidate pixel
  extent_threshold: 0.9 # the object's box (footage boxes, scored against labels) takes in the pixels above
                       # this joined to a candidate's; the candidates stay the threshold's. null: their box
  min_pixels: 1
  precision: auto      # auto | fp32 | bf16 | fp16 (auto: bf16 where the hardware runs it natively)
  backend: torch       # torch | openvino | onnxruntime (pip extras: openvino, onnx); see docs/performance.md
  model_file: null     # an exported model (detector export) for openvino/onnxruntime; null: convert at start
  threads: 0           # openvino/onnxruntime threads (0: the library's default)
  pair_filter: none    # none | rows | cols | both: low-pass the frames along these axes first, for a source
                       # with a 2-px pattern (detector/pairs.py; docs/results.md, real clutter)
tracker:
  rule: consecutive    # consecutive (the paper's W in a row) | m_of_n
  window: 31           # W: the paper's zero-false-alarm window for head-on encounters
  region_px: 10        # association region: region_px x region_px around the last centroid
  m: 16                # m_of_n only: present in m of the last n frames
  n: 31
  coast_frames: 0      # misses a confirmed track survives (0: the paper's rule)
  merge_px: null       # blobs within this many px of each other are one object (a near aircraft comes as
                       # several); null: every candidate on its own (the paper's)
  region_covers_object: false  # the region is at least the object's size (the paper's: fixed)
  max_rate_px_s: null  # also follow a track's own motion up to this image rate (aircraft crossing the view
                       # faster than half the region per frame); null: the paper's fixed region
