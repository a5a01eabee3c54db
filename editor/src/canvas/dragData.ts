// What the palette puts in a drag for the canvas to read on drop: a block
// type to add, or a served file to mount as a subsystem.
export const DRAG_BLOCK_TYPE = 'application/x-usc-block-type';
export const DRAG_MOUNT_FILE = 'application/x-usc-mount-file';
