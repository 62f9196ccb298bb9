# One ball candidate (blob) found in one image.
# Pixel convention (OpenCV): u = column, v = row, (0, 0) = centre of the top-left pixel.
# Same fields, order and types as BallCandidate.idl beside this file.

float64 u               # [px] centroid column, image (camera optical) frame
float64 v               # [px] centroid row, image frame
float64 radius          # [px] apparent ball radius
float64 radius_sigma    # [px] 1-sigma uncertainty of radius
float64 centre_sigma    # [px] 1-sigma uncertainty of the centroid, per axis (u and v)
uint32 bbox_x           # [px] bounding box left column (inclusive)
uint32 bbox_y           # [px] bounding box top row (inclusive)
uint32 bbox_width       # [px] bounding box width
uint32 bbox_height      # [px] bounding box height
float64 area            # [px^2] blob area
float64 perimeter       # [px] blob contour length
float64 circularity     # [0..1] 4*pi*area/perimeter^2, 1 = perfect disc
float64 score           # [0..1] detector confidence that this is the ball
