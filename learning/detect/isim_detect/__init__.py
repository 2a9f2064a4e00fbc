"""isim_detect: training of InterceptSim's compact single-class balloon detector (PyTorch, CPU)
and its ONNX export for the C++ cv::dnn detector. letterbox: the C++ side's letterbox; data: the
`interceptsim dataset` format read into memory; model: the network and its in-graph decode;
targets: label -> cell assignment and a numpy decode; train: training, evaluation, export;
`python3 -m isim_detect`: the CLI."""
from .letterbox import PAD_VALUE, Letterbox, letterbox, resize_bilinear
from .model import DecodedDetector, Detector, ModelConfig

__all__ = ["PAD_VALUE", "Letterbox", "letterbox", "resize_bilinear", "Detector", "DecodedDetector",
           "ModelConfig"]
