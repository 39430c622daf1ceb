//! Print the modal table of the default vehicle.
fn main() {
    let modes = ridespec::spectral::halfcar::modes(&ridespec::spectral::Vehicle::default()).unwrap();
    println!("{}", serde_json::to_string_pretty(&modes).unwrap());
}
