#!/usr/bin/python3
"""An object-pose estimator on OpenCV's own AprilTag detector (cv2.aruco, Debian's
python3-opencv), used in place of vfgrasp's built-in pipeline.

Every detected tag of the object's layout contributes its four corners; one cv2.solvePnP over
all of them (object-frame corners from camera.tag_corners) gives X_CO. A frame without a layout
tag is (None, "no_tag"); a fit whose RMS reprojection error exceeds MAX_RMS_PX is
(None, "reprojection_error").

Run it:  PYTHONPATH=build/python /usr/bin/python3 experiments/python/aruco_estimator.py [SCENARIO] [--duration S]
"""
import cv2
import numpy as np

from example_cli import load_example_scenario

MAX_RMS_PX = 2.0
# cv2.aruco's corner k is corner ARUCO_TO_VFGRASP[k] of vfgrasp's (the AprilTag detector's) order,
# as checked against the projected true corners of vfgrasp.render(...)["tags"].
ARUCO_TO_VFGRASP = [1, 0, 3, 2]


class ArucoEstimator:
    def __init__(self):
        # OpenCV 4.6's API (Debian 12): DetectorParameters_create; DetectorParameters() crashes.
        self.dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)
        self.parameters = cv2.aruco.DetectorParameters_create()
        self.parameters.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_APRILTAG

    def __call__(self, frame, camera):
        grey = cv2.cvtColor(frame.bgr, cv2.COLOR_BGR2GRAY)
        corners, ids, _ = cv2.aruco.detectMarkers(grey, self.dictionary, parameters=self.parameters)
        object_points, image_points = [], []
        for c, tag_id in zip(corners, [] if ids is None else ids.ravel()):
            if int(tag_id) not in camera.tag_corners:
                continue
            object_points.append(camera.tag_corners[int(tag_id)][ARUCO_TO_VFGRASP])
            image_points.append(c.reshape(4, 2))
        if not object_points:
            return None, "no_tag", "cv2.aruco found no tag of the layout"
        obj = np.concatenate(object_points).astype(np.float64)
        img = np.concatenate(image_points).astype(np.float64)
        flag = cv2.SOLVEPNP_IPPE if len(obj) == 4 else cv2.SOLVEPNP_ITERATIVE
        ok, rvec, tvec = cv2.solvePnP(obj, img, camera.K, camera.distortion, flags=flag)
        if not ok:
            return None, "reprojection_error", "solvePnP failed"
        projected, _ = cv2.projectPoints(obj, rvec, tvec, camera.K, camera.distortion)
        rms = float(np.sqrt(np.mean(np.sum((projected.reshape(-1, 2) - img) ** 2, axis=1))))
        if rms > MAX_RMS_PX:
            return None, "reprojection_error", f"RMS {rms:.2f} px"
        return cv2.Rodrigues(rvec)[0], tvec.ravel()


def main():
    import vfgrasp

    sc = load_example_scenario(__doc__.splitlines()[0])
    for name, estimator in (("built-in apriltag", None), ("cv2.aruco", ArucoEstimator())):
        s = vfgrasp.run(sc, estimator=estimator)["summary"]
        print(f"{name:17s}: status {s['status']}, grasp kept {s['grasp_kept']}, switches "
              f"{s['switch_count']}, unavailable {s['unavailable_intervals']}, final error "
              f"{1e3 * s['final_position_error_m']:.3f} mm / {s['final_attitude_error_deg']:.4f} deg")


if __name__ == "__main__":
    main()
